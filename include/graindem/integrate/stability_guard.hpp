#pragma once
// The stability guard and the guarded run live in run/ (run control sits
// above the integrators); this header includes both for code that names it.
#include <graindem/run/guarded_run.hpp>
#include <graindem/run/stability_guard.hpp>
