"""The names of the RQA outputs (SPEC §9), in the kernels' order; light, for the workflow's job layout."""

QUANTIFIERS = ("RR", "DET", "L", "L_max", "ENTR", "LAM", "TT", "V_max", "T1", "T2", "RPDE", "CLS", "TRANS")
OUTPUTS = (*QUANTIFIERS, "epsilon")
