#pragma once
#include <graindem/alpha/a.hpp>
