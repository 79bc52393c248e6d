// A fixture for the layering test: ODE outside common/sim.
#include <ode/ode.h>
