# The kit's skeleton model: one pin-level block (a scaler) behind a TLM host interface, with a
# loosely-timed twin, a bench, a golden check, a hidden CLI command and tests. It exists to show
# (and test) that a model is one folder and one call; copy its shape, not its content.
vrw_add_model(passthrough)
