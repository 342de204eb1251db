// expect: the decomposition must be serial_decomposition or model
// A decomposition without one of the hooks the step calls (here the
// rebuild's redistribute) is refused where the simulation is composed, not
// deep inside the step.
#include <graindem/graindem.hpp>
struct without_redistribute : graindem::serial_decomposition {
  template <class... A>
  void redistribute(A&&...) = delete;
};
int main() {
  using law = graindem::contact_law<graindem::hertz>;
  graindem::basic_simulation<without_redistribute, law, graindem::velocity_verlet> sim(
      graindem::particles{}, graindem::domain{}, graindem::material_table{}, law{}, graindem::velocity_verlet{}, {});
}
