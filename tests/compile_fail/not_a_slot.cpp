// expect: every slot needs a slot_kind
#include <graindem/graindem.hpp>
struct half_baked { static constexpr int history_size = 0; };
graindem::contact_law<graindem::hertz, half_baked> law;
int main() {}
