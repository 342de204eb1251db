// expect: plane_wall<Law>: Law must be a graindem::contact_law
#include <graindem/graindem.hpp>
graindem::plane_wall<graindem::hertz> wall;
int main() {}
