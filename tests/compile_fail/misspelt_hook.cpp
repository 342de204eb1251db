// expect: declares hooks.near_list but has no attach
// A declared hook with a misspelt name (rebuilt for rebuild) is refused.
#include <graindem/graindem.hpp>
struct sticky_floor {
  static constexpr graindem::external_hooks hooks{.near_list = true};
  void add_forces(graindem::force_context&) {}
  void attach(graindem::particles&, std::size_t) {}
  void rebuilt(graindem::particles&, const graindem::material_table&, double) {}
};
int main() {
  using law = graindem::contact_law<graindem::hertz>;
  auto sim = graindem::make_simulation(graindem::particles{}, graindem::domain{}, graindem::material_table{},
                                       law{}, graindem::velocity_verlet{}, {}, sticky_floor{});
}
