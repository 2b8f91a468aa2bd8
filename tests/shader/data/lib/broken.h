// A header with an error on line 4.
float broken() {
    float x = 1.0;
    return x + undeclared_identifier;
}
