# The emitted kernels (bipedgen::kernels) land here with the derivation (issue 4).
