// Where the shipped robots and gaits are: BIPEDGEN_DATA_DIR in the environment,
// else share/bipedgen in the first folder above the program (or the Python
// module) that has one. That is <prefix>/share/bipedgen for an installed tree
// and <build>/share/bipedgen for a build tree, so no path is built in.
#pragma once

#include <string>

namespace bipedgen::app {

// The folder holding robots/ and data/gait/. Found once per process; when no
// folder above the code has one, the installed layout's place next to the code
// (so that a missing default names where it was looked for).
std::string DataDir();

}  // namespace bipedgen::app
