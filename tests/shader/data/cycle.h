// Includes itself without an include guard.
#include "cycle.h"
