// A fixture for the layering test: an include of a module layers.txt does not know.
#include "plugins/extra.hpp"
