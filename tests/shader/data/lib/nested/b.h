#ifndef LIB_NESTED_B_H
#define LIB_NESTED_B_H
#include "../c.h"
float value_b() {
    return VALUE_C;
}
#endif
