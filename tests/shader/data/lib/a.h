#ifndef LIB_A_H
#define LIB_A_H
#include "nested/b.h"
float value_a() {
    return value_b() * 2.0;
}
#endif
