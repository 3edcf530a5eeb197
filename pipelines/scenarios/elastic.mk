# Per-scenario pipeline settings for ELASTIC (included by study.mk after the preset): the wire's
# stiffness and damping vary in the replays (with friction), the curve is over stiffness and the
# report has the stiffness x damping heat map (the paper's Fig. 7). No named friction materials.
VARY := all
CURVE_PARAM := stiffness
HEATMAP := stiffness damping
CONDITIONS :=
