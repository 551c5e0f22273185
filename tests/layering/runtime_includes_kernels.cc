// Compiled only by the layering test: what runtime/ links, it sees.
#include <bipedgen/generated/biped_kernels.h>
#include <bipedgen/model/robot_model.h>
