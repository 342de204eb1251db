// expect: needs the history lifetime reset_on_separation
// JKR holds a pair past contact; a history kept until the next rebuild would
// let a parted pair attract again from afar.
#include <graindem/graindem.hpp>
namespace lm = graindem::lammps;
graindem::contact_law<lm::normal<lm::normal_model::jkr>, lm::tangential<lm::tangential_model::mindlin>> law;
int main() {}
