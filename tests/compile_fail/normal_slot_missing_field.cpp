// expect: reads a result of the normal slot
// tangential_history takes its spring and dashpot from the normal slot
// (kt, gammat); a normal slot that sets only Fn and kn cannot serve it.
#include <graindem/graindem.hpp>
struct bare_normal : graindem::hertz {
  static constexpr const char* name = "bare_normal";
  static constexpr graindem::contact_fields provides = graindem::contact_field::Fn | graindem::contact_field::kn;
};
graindem::contact_law<bare_normal, graindem::tangential_history<>> law;
int main() {}
