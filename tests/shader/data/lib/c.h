#define VALUE_C 0.25
