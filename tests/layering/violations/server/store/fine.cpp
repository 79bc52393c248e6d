// A fixture for the layering test: allowed includes, which must not be reported.
#include <sqlite3.h>

#include "common/core/rng.hpp"
#include "server/opt/optimizer.hpp"
