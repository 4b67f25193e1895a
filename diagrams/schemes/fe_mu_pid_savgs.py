"""``fe-mu-pid-savgs`` (ours, after Feng et al., IEEE TVT 2022): FE-PID-SAVGS with a mu design.

The attitude PID's references through beta, as ``fe-pid-savgs``; the ride controller is the D-K
design (:func:`savgs_drake.synthesis.recipes.fe_mu_pid_savgs_design`) from FE-PID-SAVGS's own
H-infinity set instead of the H-infinity design itself.
"""

from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.diagrams.schemes.fe_pid_savgs import SCHEME as FE_PID

from savgs_drake.synthesis.recipes import FePidSavgsDesign, fe_mu_pid_savgs_design


def robust(design, request, uncertainty):
    """The ride loop's mu design (the attitude PID acts on top of it and is not in N)."""
    from savgs_drake.analysis.robust import full_car_case

    return full_car_case("fe-mu-pid-savgs (mu part)", design.fe.hinf, design.fe.fecl, uncertainty)


SCHEME = Scheme(name="fe-mu-pid-savgs", cars=("full",), add=FE_PID.add,
                design=lambda request: fe_mu_pid_savgs_design(request.weights or None),
                design_type=FePidSavgsDesign, robust=robust, weights_file=FE_PID.weights_file,
                measurements=FE_PID.measurements,
                summary="FE-PID-SAVGS with the ride controller from mu-synthesis (D-K)")
