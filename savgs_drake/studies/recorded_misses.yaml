# Recorded misses: the chapter targets that the full records (the chapters' defaults) miss, each
# measured and explained in the README's chapter sections (quoted briefly here).
#
# Per chapter, a list of
#   check:  a regular expression searched in the check's name (Python `re.search`);
#   reason: why it misses, as measured.
# A failing check takes the reason of the first entry of its chapter that matches
# (savgs_drake.studies.results.explain). A check that fails with no reason is unexplained, and the
# chapter tests fail on it. A miss on a record shorter than the target's is not listed here: it
# gets its reason from the record's length (savgs_drake.studies.results.short_record).

chapter4:
  - check: '^random road RCI improvement >= 30%'
    reason: >-
      beyond what this design reaches on this plant: the H2 bound of the same synthesis plant
      needs ~3.3 rad/s rms link rate for 30 % even for the optimal linear controller, and our
      H-infinity design sits ~8 points under the bound at its 3.5 rad/s, ~4 of them the
      H-infinity criterion (it flattens the weighted worst case instead of minimising the rms;
      on the linear plant it scores 26.8 % at 3.3 rad/s, the bound 30.5 %) and ~3.5 the
      nonlinear loop (inner-loop saturations, angle limits, the damper's nonlinearity); pushing
      harder rides the link limits with no gain (README, chapter 4, the frontier)
  - check: '^stretch: mean RCI within 2 points of the H2 bound'
    reason: >-
      ~8 points under the bound: ~4 are the H-infinity criterion (the same controller on the
      linear plant scores 26.8 % at 3.3 rad/s, the bound 30.5 %) and ~3.5 the nonlinear loop;
      H2-SAVGS (the H2 design, run) gains ~5 points at 4.3-4.6 rad/s, and road preview or more
      inner-loop bandwidth would be next (README, chapter 4)
  - check: '^H2-SAVGS random road RCI >= 30% with RHI not worse than passive'
    reason: >-
      27.5-29.2 % (RHI +1.5..+3.4 %): the same controller on its synthesis plant gives 33.2 % at
      4.0 rad/s, so ~4-6 points are the nonlinear loop (the digressive damper around its road
      equivalent, inner-loop saturations) and the loop asks 8-14 % more link rate than the linear
      design; the bound's own LQG (no washout, exact deflection sensor) is unstable on the Drake
      corner, and the robustness the implemented one needs costs ~1 point on the linear plant
      (h2_quarter_car.yaml; README, chapter 4)
  - check: '^H2-SAVGS within 3 points of the H2 bound at its own rms link rate'
    reason: >-
      6.3-8.5 points below: ~1-2 are the robustness choices (washout, command roll-off, noisier
      deflection sensor, 10x deflection weight; the design reaches 33.2 % where the bound is
      34.3 % at 4.0 rad/s) and the rest the nonlinear loop, which also spends more link rate
      than the linear design, so the bound is read further out (README, chapter 4)

chapter5:
  - check: 'F-H2-SENSOR-PREVIEW-SAVGS rear RCI >= 41 % with tyre peaks'
    reason: >-
      the rear RCI is met on every seed (42-47 %) and the mean rms tyre deflection is passive's
      (-1.3..+1.3 %); the peaks miss at single corners (front left 13-15 % over passive on seeds
      0 and 1, front right 17 % on seed 2, rear left 4 % on seed 0), though the sensor improved
      every road-A peak by 10-31 points over the same design without preview: the H2 cost weighs
      rms values, not the single wheel-hop events the peaks are (README, chapter 5,
      F-H2-SENSOR-PREVIEW-SAVGS)
  - check: 'F-H2-PREVIEW-SAVGS rear RCI >= 41 % with tyre peaks'
    reason: >-
      the rear RCI is met on every seed (44-48 %); the tyre peaks are the miss: the front corners,
      which no preview reaches, keep F-H2-SAVGS's trade (peaks 6-32 % over passive on road A, its
      weights' W_t inert as F-SAVGS's), and at the rear the preview improved every peak, by 3-23
      points over the same design without it, but RL stays 8-10 % over passive (RR up to 3 %);
      the H2 design buys the corners' comfort in the wheel-hop band (README, chapter 5,
      F-H2-PREVIEW-SAVGS)
  - check: '^road A seed \d+: F-SAVGS RCI improvement >= thesis per corner'
    reason: >-
      gamma is set by the corner-acceleration invariant point at wheel hop (10.4 Hz), which no
      controller moves, so the printed W_t is inert; the thesis's pair (27-41 % RCI with tyre
      peaks within 2 %) does not follow on this plant with these measurements (README,
      chapter 5)
  - check: '^road C seed \d+: F-SAVGS RCI >= '
    reason: >-
      the same inert W_t (gamma on the wheel-hop invariant point); one controller, designed with
      the dampers at their slope at rest, serves both roads as in the thesis (README, chapter 5)
  - check: '^road [AC] seed \d+: F-SAVGS tyre peak not worse than passive'
    reason: >-
      the RCI the controller buys comes half from the 9-12 Hz band, paid with wheel-hop tyre
      deflection; making W_t active trades ~0.7 RCI points per % of rms tyre deflection
      (hinf_full_car_road_holding.yaml; README, chapter 5)

chapter6:
  - check: '^road A seed [12]: FE-SAVGS heave rms improvement >= '
    reason: >-
      a narrow miss (1.0 and 0.3 points on seeds 1 and 2, met on seed 0) of the weights'
      balance: W_trk x 30000 keeps z_lin within a link's reach, and the body weights and W_act
      trade heave against pitch, roll and the 2 Hz PSD, which are met (hinf_fe_savgs.yaml;
      README, chapter 6)
  - check: '^road C seed \d+: FE-SAVGS (heave PSD at ~2 Hz reduced|better than F-SAVGS on heave rms)'
    reason: >-
      the bound is the link's range: the design's linear closed loop asks z_lin up to 0.033 m
      (rms 0.010 m), beyond a link's reach 8-10 % of the time, so the links reach 0 and 160 deg
      and FE-SAVGS falls behind F-SAVGS there (README, chapter 6)

chapter7:
  - check: '^road A seed 0: FE-PID-SAVGS heave rms improvement >= '
    reason: >-
      39.5 % against 39.55 % (0.05 points): W_trk x 150000 (hinf_fe_pid_savgs.yaml) trades road
      comfort for attitude and puts road A where the thesis's FE-PID-SAVGS has it (README,
      chapter 7)
  - check: '^steady cornering a_y (5|8|9|10)\.0 m/s\^2: roll reduced'
    reason: >-
      the links' reach: from 5 m/s^2 on PID-SAVGS's links are at 0 and 160 deg (a rear link
      gives -0.017..+0.019 m of z_lin, less than the 0.022 m the roll needs at 5 m/s^2), and
      FE-PID-SAVGS trails PID-SAVGS, its FE loop tracking the references with slow modes
      (17-150 s) in the 8 s window (README, chapter 7)
  - check: '^step steer a_y (1|3|5|10)\.0 m/s\^2: peak roll reduced'
    reason: >-
      FE-PID-SAVGS sits 12-14 points behind PID-SAVGS: the W_trk x 150000 trade of road comfort
      against attitude (hinf_fe_pid_savgs.yaml); at 10 m/s^2 also the links' reach (README,
      chapter 7)
  - check: '^accel-brake: (pid-savgs|fe-pid-savgs) braking pitch corrected by >= '
    reason: >-
      the tuned pitch gains (attitude_pid.yaml) cut the braking pitch by 48 %, short of the
      thesis's ~50 %: pitch p 100 gets 59 % but brings the peak electrical power to 493 W,
      against the 500 W limit (README, chapter 7)
chapter7-vehicle:
  - check: '^vehicle: road A seed 0: FE-PID-SAVGS heave rms improvement >= '
    reason: >-
      39.5 % against 39.55 % (0.05 points), as on today's car: the vehicle rides as today's car
      does (heave acceleration rms within 0.2 % for passive and F-SAVGS on road A), and W_trk x
      150000 (hinf_fe_pid_savgs.yaml) trades road comfort for attitude (README, chapter 7 and the
      vehicle)
  - check: '^vehicle: steady cornering a_y 5\.0 m/s\^2: roll reduced'
    reason: >-
      the links' reach, as on today's car (PID-SAVGS's links at their limits), against a passive
      roll 17 % larger on the vehicle (1.81 against 1.55 deg: its roll centres about 22 mm below
      the ground and the corner masses' roll moment, analysis/roll_centre.py): PID-SAVGS takes off 1.37 deg
      on both cars, which leaves 0.44 deg of the vehicle's; FE-PID-SAVGS trails PID-SAVGS as on
      today's car (README, the vehicle)
  - check: '^vehicle: step steer a_y 5\.0 m/s\^2: peak roll reduced'
    reason: >-
      FE-PID-SAVGS 68 % sits 11 points behind PID-SAVGS's 79 %, the W_trk x 150000 trade of road
      comfort against attitude (hinf_fe_pid_savgs.yaml), as on today's car (58 % there); PID-SAVGS
      meets the target with its links at their limits (README, the vehicle)
  - check: '^vehicle: accel-brake: (pid-savgs|fe-pid-savgs) braking pitch corrected by >= '
    reason: >-
      the passive vehicle pitches 19 % more under braking than today's car (1.37 against 1.15
      deg): its corners are rigid fore and aft, so the four corners' 62.5 kg decelerate at the
      wheel centres' height and add 15 % to the pitch moment, and its peak deceleration is 8.53
      m/s^2 against the profile's 8.0 (together 1.40 deg predicted); the PID's gains, tuned on
      today's car to 48 % with 493 W of 500 W peak power, take off about the same 0.6 deg on both
      cars, a smaller share of the larger pitch (README, the vehicle)

robustness:
  - check: '^fe-mu-pid-savgs: mixed mu_RP below fe-pid-savgs'
    reason: >-
      D-K accepted no step, so the design is FE-PID-SAVGS's own: its K steps lowered the mixed
      mu_RP by 0.5 % (1.051 -> 1.046 on the D-K grid), under the 1 % that pays for 40 more
      controller states. FE-PID-SAVGS's RP peak sits at 1.1 Hz, where the payload's real block
      sets it; the K steps see only the actuators' complex blocks, and with the real blocks
      scaled as complex ones they raised the mixed bound instead (README, "Robust by design")
