#pragma once
#include <graindem/beta/b.hpp>
