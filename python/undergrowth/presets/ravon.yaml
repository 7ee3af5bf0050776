# RAVON (paper Sec. III): the defaults.
vehicle: {}
