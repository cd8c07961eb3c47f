# The batch test on Justin: the restart variant, everything else the defaults
# (docs/solver_config.md).
variant: subchains-iterative
