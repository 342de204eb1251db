// expect: the integrator needs initial_integrate
#include <graindem/graindem.hpp>
struct euler { void step(graindem::particles&, double) {} };
int main() {
  using law = graindem::contact_law<graindem::hertz>;
  auto sim = graindem::make_simulation(graindem::particles{}, graindem::domain{}, graindem::material_table{},
                                       law{}, euler{}, {});
}
