#pragma once
// Everything graindem offers, in one include.
#include <graindem/version.hpp>

#include <graindem/core/archive.hpp>
#include <graindem/core/error.hpp>
#include <graindem/core/lanes.hpp>
#include <graindem/core/parallel.hpp>
#include <graindem/core/random.hpp>
#include <graindem/core/vec3.hpp>

#include <graindem/storage/particles.hpp>

#include <graindem/material/material_table.hpp>
#include <graindem/material/paper_material.hpp>
#include <graindem/material/time_step.hpp>

#include <graindem/contact/contact.hpp>
#include <graindem/contact/contact_builder.hpp>
#include <graindem/contact/contact_law.hpp>
#include <graindem/contact/hertz.hpp>
#include <graindem/contact/hooke.hpp>
#include <graindem/contact/kinematics.hpp>
#include <graindem/contact/lammps/normal.hpp>
#include <graindem/contact/lammps/rolling.hpp>
#include <graindem/contact/lammps/tangential.hpp>
#include <graindem/contact/lammps/model_string.hpp>
#include <graindem/contact/chosen_slot.hpp>
#include <graindem/contact/law_coefficients.hpp>
#include <graindem/contact/pair_forces.hpp>
#include <graindem/contact/pair_forces_simd.hpp>
#include <graindem/contact/rolling_epsd.hpp>
#include <graindem/contact/sjkr.hpp>
#include <graindem/contact/slot.hpp>
#include <graindem/contact/tangential_history.hpp>

#include <graindem/neighbor/brute_force.hpp>
#include <graindem/neighbor/cell_grid.hpp>
#include <graindem/neighbor/kd_tree.hpp>
#include <graindem/neighbor/pair_history.hpp>
#include <graindem/neighbor/verlet_list.hpp>

#include <graindem/core/domain.hpp>
#include <graindem/boundary/domain_upkeep.hpp>
#include <graindem/boundary/external_hooks.hpp>
#include <graindem/boundary/force_context.hpp>
#include <graindem/boundary/gravity.hpp>
#include <graindem/boundary/group_force.hpp>
#include <graindem/boundary/plane_wall.hpp>

#include <graindem/run/guarded_run.hpp>
#include <graindem/run/start_state.hpp>
#include <graindem/run/stability_guard.hpp>
#include <graindem/integrate/velocity_verlet.hpp>

#include <graindem/drive/driver_set.hpp>
#include <graindem/drive/group_motion.hpp>
#include <graindem/drive/wave_generator.hpp>

#include <graindem/io/binary_archive.hpp>
#include <graindem/io/checkpoint.hpp>
#include <graindem/io/data_file.hpp>
#include <graindem/io/dump.hpp>
#include <graindem/io/progress.hpp>
#include <graindem/io/vtk.hpp>
#include <graindem/io/vtk_xml.hpp>

#include <graindem/system.hpp>

#include <graindem/prepare/channel.hpp>
#include <graindem/prepare/settle.hpp>
#include <graindem/prepare/sheets.hpp>
#include <graindem/prepare/size_distribution.hpp>
#include <graindem/prepare/stream_insertion.hpp>

#include <graindem/analyze/authors_rules.hpp>
#include <graindem/analyze/dump_series.hpp>
#include <graindem/analyze/linear_fit.hpp>
#include <graindem/analyze/packing.hpp>
#include <graindem/analyze/sensor_record.hpp>
#include <graindem/analyze/sensors.hpp>
#include <graindem/analyze/shock_analysis.hpp>
#include <graindem/analyze/theory.hpp>
#include <graindem/analyze/wave_analysis.hpp>
#include <graindem/validation/chain_impact.hpp>
