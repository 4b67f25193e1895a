"""Linear models: Drake's linearisation of the corner and the full car (QCL, FCL), the
closed-loop linearisation, the hand-derived equivalent models, the 7-DOF reference, LTI helpers."""
