// expect: Limit must be coulomb::spring_only
#include <graindem/graindem.hpp>
struct my_limit {};
graindem::tangential_history<my_limit> slot;
int main() {}
