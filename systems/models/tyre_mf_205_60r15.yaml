# The vehicle's tyres: Magic Formula coefficients of the 205/60R15 91V passenger-car tyre of
# Pacejka, "Tire and Vehicle Dynamics", 3rd ed. (Butterworth-Heinemann, 2012), Appendix 3,
# Table A3.1 (TNO MF-Tyre/MF-Swift 6.1 parameters, ISO sign convention: Fy = Kya alpha with
# Kya < 0). Every coefficient below is the table's; the scaling factors lambda are 1 and are not
# listed, and the subset kept is the one the model evaluates at zero inclination and the nominal
# inflation pressure (seed: the planar corner holds the wheel upright to the body; see
# systems/magic_formula_tyres.py for what is left out). SI units.
#
# Why this tyre on the GT (the issue asks for a published set of a size that fits the GT): it is
# the most completely published MF data set, and its nominal load sits between the GT's static
# tyre loads (3.41 kN rear, 4.32 kN front, Table 3.5), so the coefficients are used where they
# were fitted. It is narrower than a GT's tyre and its friction (mu_x 1.04, mu_y 0.88 at Fz0) is
# a touring tyre's: kept as published (no lambda tuning). Its unloaded radius (0.3135 m) is
# not used: the wheel's rolling radius is the corner's tyre radius (0.341 m, chapter 4).
nominal_load_N: 4000.0           # FNOMIN
reference_speed_m_per_s: 16.7    # LONGVL (rolling resistance's V0)
# [LONGITUDINAL_COEFFICIENTS]
pcx1: 1.579
pdx1: 1.0422
pdx2: -0.08285
pex1: 0.11113
pex2: 0.3143
pex3: 0.0
pex4: 0.001719
pkx1: 21.687
pkx2: 13.728
pkx3: -0.4098
phx1: 2.1615e-4
phx2: 0.0011598
pvx1: 2.0283e-5
pvx2: 1.0568e-4
rbx1: 13.046
rbx2: 9.718
rcx1: 0.9995
rex1: -0.4403
rex2: -0.4663
rhx1: -9.968e-5
# [LATERAL_COEFFICIENTS]
pcy1: 1.338
pdy1: 0.8785
pdy2: -0.06452
pey1: -0.8057
pey2: -0.6046
pey3: 0.09854
pky1: -15.324
pky2: 1.715
pky4: 2.0005
phy1: -0.001806
phy2: 0.00352
pvy1: -0.00661
pvy2: 0.03592
rby1: 10.622
rby2: 7.82
rby3: 0.002037
rcy1: 1.0587
rey1: 0.3148
rey2: 0.004867
rhy1: 0.009472
rhy2: 0.009754
rvy1: 0.05187
rvy2: 4.853e-4
rvy4: 94.63
rvy5: 1.8914
rvy6: 23.8
# [ROLLING_COEFFICIENTS]
qsy1: 0.00702
qsy3: 0.001515
qsy4: 8.514e-5
# [STRUCTURAL]: the relaxation lengths are the slip stiffnesses over these (MF 6.1)
longitudinal_stiffness_N_per_m: 358066.0   # LONGITUDINAL_STIFFNESS, cx0
lateral_stiffness_N_per_m: 102673.0        # LATERAL_STIFFNESS, cy0
pcfx1: 0.17504
pcfy1: 0.16365
