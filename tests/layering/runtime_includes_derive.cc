// Compiled only by the layering test: runtime/ must not see derive/'s headers.
#include <bipedgen/derive/generate.h>
