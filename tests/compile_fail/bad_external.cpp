// expect: every external interaction needs add_forces
#include <graindem/graindem.hpp>
struct wind {};
int main() {
  using law = graindem::contact_law<graindem::hertz>;
  auto sim = graindem::make_simulation(graindem::particles{}, graindem::domain{}, graindem::material_table{},
                                       law{}, graindem::velocity_verlet{}, {}, wind{});
}
