// expect: has attach or rebuild but does not declare hooks.near_list
// A rebuild hook left out of the declaration would never be called.
#include <graindem/graindem.hpp>
struct sticky_floor {
  void add_forces(graindem::force_context&) {}
  void attach(graindem::particles&, std::size_t) {}
  void rebuild(graindem::particles&, const graindem::material_table&, double) {}
};
int main() {
  using law = graindem::contact_law<graindem::hertz>;
  auto sim = graindem::make_simulation(graindem::particles{}, graindem::domain{}, graindem::material_table{},
                                       law{}, graindem::velocity_verlet{}, {}, sticky_floor{});
}
