// Includes itself twice with no include guard: 2^32 expansions before the depth limit.
#include "bomb.h"
#include "bomb.h"
