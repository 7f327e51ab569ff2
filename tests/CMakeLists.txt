# closed-loop, reproducibility, CLI and config-error tests (module unit tests live in
# <module>/test/)
