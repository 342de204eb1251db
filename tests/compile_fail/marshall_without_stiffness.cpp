// expect: reads a result that neither the normal slot
// twisting marshall takes its stiffness from the tangential model, and
// linear_nohistory has none (LAMMPS would divide by zero).
#include <graindem/graindem.hpp>
namespace lm = graindem::lammps;
graindem::contact_law<lm::normal<lm::normal_model::hertz_material>, lm::tangential<lm::tangential_model::linear_nohistory>,
                      graindem::none, lm::roll_twist<lm::rolling_model::none, lm::twisting_model::marshall>,
                      graindem::reset_on_separation>
    law;
int main() {}
