#pragma once
// A fixture for the layering test: the lowest layer including a higher one.
#include "server/store/store.hpp"
