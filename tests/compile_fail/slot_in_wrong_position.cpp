// expect: the fourth slot must be a rolling model
#include <graindem/graindem.hpp>
graindem::contact_law<graindem::hertz, graindem::none, graindem::none, graindem::sjkr> law;
int main() {}
