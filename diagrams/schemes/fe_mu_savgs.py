"""``fe-mu-savgs`` (ours; the thesis's first future work, seed 8.2): FE-SAVGS with a mu design.

The same loop as ``fe-savgs`` (the FECL's controller, the alpha/beta conversion, zero z_lin
references); the controller comes from D-K iteration on FE-SAVGS's generalised plant with the
uncertainty of ``uncertainty.yaml`` pulled out
(:func:`savgs_drake.synthesis.recipes.fe_mu_savgs_design`), started from the H-infinity design
and accepted only where the mixed mu_RP falls.
"""

from savgs_drake.diagrams.schemes import Scheme
from savgs_drake.diagrams.schemes._parts import FE_MEASUREMENTS
from savgs_drake.diagrams.schemes.fe_savgs import add

from savgs_drake.synthesis.recipes import FeMuSavgsDesign, fe_mu_savgs_design


def robust(design, request, uncertainty):
    from savgs_drake.analysis.robust import full_car_case

    return full_car_case("fe-mu-savgs", design.hinf, design.fecl, uncertainty)


SCHEME = Scheme(name="fe-mu-savgs", cars=("full",), add=add,
                design=lambda request: fe_mu_savgs_design(request.weights or None),
                design_type=FeMuSavgsDesign, robust=robust, weights_file="hinf_fe_savgs.yaml",
                measurements=FE_MEASUREMENTS,
                summary="FE-SAVGS's loop with a mu-synthesis (D-K) controller over payload, "
                        "dampers, tyres and actuators")
