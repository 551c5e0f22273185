# The sway optimization (bipedgen::optimize) lands here with issue 6.
