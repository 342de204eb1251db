// LAMMPS/LIGGGHTS dump and data files, and the progress line.
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include <graindem/graindem.hpp>

#include "support/errors.hpp"
#include "support/temp_dir.hpp"

namespace gd = graindem;

namespace {
template <class F>
std::string io_error_of(F&& f) {
  return gd::test::message_of<gd::io_error>(std::forward<F>(f));
}
using gd::test::contains;
const std::string ref = GRAINDEM_TEST_DATA "/liggghts/reference/";
}  // namespace

TEST_CASE("a written dump reads back bit for bit") {
  gd::test::temp_dir tmp;
  gd::particles p;
  for (int i = 0; i < 20; ++i)
    p.add({.id = 3 * i + 1, .type = 1 + i % 2, .radius = 1e-3 * (1 + 0.01 * i), .mass = 1e-5 / 3.0 * (i + 1),
           .position = {0.1 / 3 * i, -1e-7 * i, M_PI * i}, .velocity = {1.0 / 7, -2.0 / 9, 1e-300},
           .angular_velocity = {std::sqrt(2.0) * i, 0, -1}});
  gd::domain d;
  d.axes = {gd::axis_bounds{gd::axis_kind::periodic, 0, 0.7}, {gd::axis_kind::bounded, -1, 1},
            {gd::axis_kind::open, 0, 0}};
  {
    gd::io::dump_writer w(tmp.file("a.dump"));
    w.write(p, d, 0);
    w.write(p, d, 1000);
  }
  const auto frames = gd::io::read_dump(tmp.file("a.dump"));
  REQUIRE(frames.size() == 2);
  CHECK(frames[1].timestep == 1000);
  CHECK(frames[0].boundary[0] == "pp");
  CHECK(frames[0].boundary[1] == "ff");
  CHECK(frames[0].boundary[2] == "ss");
  const gd::domain back = frames[0].box();
  CHECK(back.axes[0].kind == gd::axis_kind::periodic);
  CHECK(back.axes[0].hi == 0.7);
  CHECK(back.axes[1].kind == gd::axis_kind::bounded);
  const gd::particles q = gd::io::to_particles(frames[1]);
  REQUIRE(q.size() == p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(q.id()[i] == p.id()[i]);
    CHECK(q.type()[i] == p.type()[i]);
    CHECK(q.radius(i) == p.radius(i));
    CHECK(q.mass(i) == p.mass(i));
    for (int a = 0; a < 3; ++a) {
      CHECK(gd::component(q.position(i), a) == gd::component(p.position(i), a));
      CHECK(gd::component(q.velocity(i), a) == gd::component(p.velocity(i), a));
      CHECK(gd::component(q.angular_velocity(i), a) == gd::component(p.angular_velocity(i), a));
    }
  }
}

TEST_CASE("dump columns may come in any order, scaled, or as diameter and density") {
  gd::test::temp_dir tmp;
  const std::string f = tmp.write("b.dump",
                                  "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp ff ff\n"
                                  "0 2\n-1 1\n0 4\nITEM: ATOMS vz xs id ys density diameter zs type extra\n"
                                  "0.5 0.25 7 0.5 2500 0.002 0.5 2 9\n"
                                  "-1 0.75 3 0 1000 0.004 1 1 9\n");
  const auto fr = gd::io::read_last_frame(f);
  CHECK(fr.timestep == 5);
  const gd::particles p = gd::io::to_particles(fr);
  REQUIRE(p.size() == 2);
  CHECK(p.id()[0] == 7);
  CHECK(p.type()[0] == 2);
  CHECK(p.position(0).x == 0.5);
  CHECK(p.position(0).y == 0.0);
  CHECK(p.position(0).z == 2.0);
  CHECK(p.velocity(0).z == 0.5);
  CHECK(p.radius(1) == 0.002);
  CHECK(p.mass(0) == gd::sphere_mass(0.001, 2500));
  CHECK(p.position(1).x == 1.5);
}

TEST_CASE("malformed dumps give an error naming the file and line") {
  gd::test::temp_dir tmp;
  const std::string head = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n";
  auto read = [&](const std::string& name, const std::string& body) {
    return io_error_of([&] { gd::io::to_particles(gd::io::read_last_frame(tmp.write(name, body))); });
  };
  CHECK(contains(read("trunc", head + "ITEM: ATOMS id radius mass x y z\n1 0.001 1 0 0 0\n"),
                 "file ends in the middle of a frame"));
  CHECK(contains(read("nan", head + "ITEM: ATOMS id radius mass x y z\n1 0.001 1 0 0 0\n2 0.001 1 0 x 0\n"),
                 "nan:11: 'x' is not a number"));
  CHECK(contains(read("count", head + "ITEM: ATOMS id radius mass x y z\n1 0.001 1 0 0 0\n2 0.001 1 0 0\n"),
                 "row has 5 values for 6 columns"));
  CHECK(contains(read("nox", head + "ITEM: ATOMS id radius mass y z\n1 0.001 1 0 0\n2 0.001 1 0 0\n"),
                 "no 'x', 'xs' or 'xu' column"));
  CHECK(contains(read("nomass", head + "ITEM: ATOMS id radius x y z\n1 0.001 0 0 0\n2 0.001 0 0 0\n"),
                 "no 'mass' or 'density' column"));
  CHECK(contains(read("noid", head + "ITEM: ATOMS radius mass x y z\n0.001 1 0 0 0\n0.001 1 0 0 0\n"),
                 "no 'id' column"));
  CHECK(contains(read("dup", head + "ITEM: ATOMS id radius mass x y z\n1 0.001 1 0 0 0\n1 0.001 1 0 0 0\n"),
                 "row 2: particle id 1 is used twice"));
  CHECK(contains(read("neg", head + "ITEM: ATOMS id radius mass x y z\n1 -0.001 1 0 0 0\n2 0.001 1 0 0 0\n"),
                 "row 1: particle 1: radius -0.001"));
  CHECK(contains(read("tri", "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS xy xz yz pp pp pp\n"),
                 "triclinic"));
  CHECK(contains(read("junk", "hello\n"), "expected 'ITEM: TIMESTEP'"));
  CHECK(contains(read("empty", ""), "holds no frame"));
  CHECK(contains(io_error_of([&] { gd::io::read_dump(tmp.file("missing")); }), "cannot open dump file"));
  // a missing mass column is fine when a density is given
  const gd::particles p = gd::io::to_particles(
      gd::io::read_last_frame(tmp.write("dens", head + "ITEM: ATOMS id radius x y z\n1 0.001 0 0 0\n2 0.001 0 0 0\n")),
      {.density = 2500, .radius = std::nullopt});
  CHECK(p.mass(1) == gd::sphere_mass(0.001, 2500));
}

TEST_CASE("data files (atom_style granular) read as LIGGGHTS reads them") {
  // The packing reference: LIGGGHTS read packing.data and dumped its masses.
  const gd::io::data_file data = gd::io::read_data_file(ref + "packing.data");
  CHECK(data.atoms.size() == 300);
  CHECK(data.atom_types == 1);
  CHECK(data.hi[0] == 0.015);
  const auto frame = gd::io::read_dump(ref + "packing.dump").front();
  const gd::particles dumped = gd::io::to_particles(frame);
  for (std::size_t i = 0; i < dumped.size(); ++i) {
    const std::size_t j = std::size_t(data.atoms.index_of(dumped.id()[i]));
    CHECK(data.atoms.mass(j) == dumped.mass(i));  // bit for bit
    CHECK(data.atoms.position(j).z == dumped.position(i).z);
    CHECK(data.atoms.velocity(j).x == dumped.velocity(i).x);
    CHECK(data.atoms.angular_velocity(j).y == dumped.angular_velocity(i).y);
  }
}

TEST_CASE("malformed data files give an error naming the file and line") {
  gd::test::temp_dir tmp;
  auto read = [&](const std::string& body) {
    return io_error_of([&] { gd::io::read_data_file(tmp.write("x.data", body)); });
  };
  const std::string head = "title\n\n2 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\n";
  CHECK(contains(read(head + "Atoms\n\n1 1 0.002 2500 0 0 0\n"), "file ends inside section 'Atoms'"));
  CHECK(contains(read(head + "Atoms\n\n1 1 0.002 2500 0 0 0\n2 1 0.002 2500 0 0\n"), "x.data:12: an Atoms line"));
  CHECK(contains(read(head + "Atoms # full\n\n1 1 0.002 2500 0 0 0\n2 1 0.002 2500 0 0 0\n"),
                 "atom style 'full' is not granular"));
  CHECK(contains(read(head + "Bonds\n\n1 1 1 2\n"), "section 'Bonds' cannot be read"));
  CHECK(contains(read(head + "Atoms\n\n1 1 0.002 2500 0 0 0\n2 1 0.002 2500 0 0 0\n\nVelocities\n\n1 0 0 0 0 0 0\n3 0 0 0 0 0 0\n"),
                 "velocity for unknown atom id 3"));
  CHECK(contains(read("title\n\n1 1 xlo xhi\n"), "does not give the number of atoms"));
  CHECK(contains(read(head + "Atoms\n\n1 1 -0.002 2500 0 0 0\n2 1 0.002 2500 0 0 0\n"), "radius -0.001"));
}

TEST_CASE("dump extra columns, the channel's declared extent, and VTK output") {
  gd::test::temp_dir tmp;
  gd::particles p;
  for (int i = 0; i < 5; ++i)
    p.add({.id = i + 1, .radius = 1e-3, .mass = 1e-5, .position = {0.001 * i, 0.01 * i, 0.002 + 0.001 * i},
           .velocity = {0, 0.5 * i, 0}});
  const gd::domain d = gd::domain::channel(0.02, 0.3);
  const std::vector<double> fmag{1, 2, 3, 4, 5}, sxx{-1e-9, -2e-9, -3e-9, -4e-9, -5e-9};
  const std::vector<gd::io::extra_column> extra{{"f_mag", &fmag}, {"c_stress[1]", &sxx}};
  {
    gd::io::dump_writer w(tmp.file("x.dump"), {"id", "x", "y", "z"});
    w.write(p, d, 7, extra);
  }
  const gd::io::dump_frame f = gd::io::read_last_frame(tmp.file("x.dump"));
  // y between the end walls is the channel, whatever the particles do
  CHECK(f.boundary[1] == "ff");
  CHECK(f.lo[1] == 0);
  CHECK(f.hi[1] == 0.3);
  CHECK(f.boundary[2] == "ss");
  REQUIRE(f.column("c_stress[1]") == 5);
  for (std::size_t i = 0; i < 5; ++i) {
    CHECK(f.at(i, std::size_t(f.column("f_mag"))) == fmag[i]);
    CHECK(f.at(i, 5) == sxx[i]);
  }
  const std::vector<double> short_column{1, 2};
  CHECK_THROWS_WITH_AS(gd::io::dump_writer(tmp.file("y.dump")).write(p, d, 0, {{"short", &short_column}}),
                       doctest::Contains("'short' has 2 values for 5 particles"), gd::configuration_error);

  gd::io::write_vtk(tmp.file("x.vtk"), p, 0.25, extra);
  std::ifstream in(tmp.file("x.vtk"));
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  CHECK(text.find("DATASET POLYDATA\n") != std::string::npos);
  CHECK(text.find("POINTS 5 double\n") != std::string::npos);
  CHECK(text.find("VERTICES 5 10\n") != std::string::npos);
  CHECK(text.find("VECTORS velocity double\n0 0 0\n0 0.5 0\n") != std::string::npos);
  CHECK(text.find("SCALARS c_stress_1_ double 1\nLOOKUP_TABLE default\n-1e-09\n") != std::string::npos);
  CHECK(text.find("TIME 1 1 double\n0.25\n") != std::string::npos);
}

TEST_CASE("the progress line of a resumed run estimates the time left from its own pace") {
  gd::test::temp_dir tmp;
  const std::string path = tmp.file("progress.txt");
  std::FILE* f = std::fopen(path.c_str(), "w");
  REQUIRE(f);
  {
    // resumed at 90 %: after a second it has done 5 points more, so the last
    // 5 points take about as long again (the whole run's fraction over this
    // piece's wall time would say ~0 s)
    gd::io::progress_bar bar("P wave", f, 0.90);
    bar.update(0.90, 0.0, 0.0, true);
    std::this_thread::sleep_for(std::chrono::milliseconds(1200));
    bar.update(0.95, 0.1, 1e6, true);
    bar.stop(0.95, 0.1, 1e6);
  }
  std::fclose(f);
  std::ifstream in(path);
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  // the first line, at the fraction it started from, knows nothing yet
  CHECK(contains(text, " 90.0%"));
  CHECK(contains(text, "left ?"));
  // the stopped run's last line is drawn where it stopped, not at 100 %
  CHECK(contains(text, " 95.0%"));
  CHECK_FALSE(contains(text, "100.0%"));
  const auto at = text.rfind("left ");
  REQUIRE(at != std::string::npos);
  int minutes = -1, seconds = -1;
  REQUIRE(std::sscanf(text.c_str() + at, "left %dm%ds", &minutes, &seconds) == 2);
  CHECK(60 * minutes + seconds >= 1);
  CHECK(text.back() == '\n');
}

TEST_CASE("the progress line redraws only on a terminal; into a log it writes a plain line every 5 %") {
  gd::test::temp_dir tmp;
  auto draw = [&](const std::string& name, gd::io::progress_style style) {
    const std::string path = tmp.file(name);
    std::FILE* f = std::fopen(path.c_str(), "w");
    REQUIRE(f);
    {
      gd::io::progress_bar bar("settling", f, 0, style);
      CHECK(bar.redraws() == (style == gd::io::progress_style::redraw));
      for (int k = 1; k <= 200; ++k) bar.update(k / 200.0, 1e-3 * k, 1e5 * k);
      bar.finish(0.2, 2e7);
    }
    std::fclose(f);
    std::ifstream in(path);
    return std::string{std::istreambuf_iterator<char>(in), {}};
  };
  // a file is not a terminal: automatic gives plain lines
  const std::string log = draw("log.txt", gd::io::progress_style::automatic);
  CHECK(log.find('\r') == std::string::npos);
  const auto lines = std::count(log.begin(), log.end(), '\n');
  CHECK(lines >= 19);
  CHECK(lines <= 22);
  CHECK(contains(log, "  5.0%"));
  CHECK(contains(log, "100.0%"));
  // asked to redraw, it does so in place (one line, ended once)
  const std::string tty = draw("tty.txt", gd::io::progress_style::redraw);
  CHECK(tty.find('\r') != std::string::npos);
  CHECK(std::count(tty.begin(), tty.end(), '\n') == 1);
}

namespace {
// The appended block of a .vtp file's DataArray `name`: its declaration's
// offset, then a UInt64 byte count and the values.
template <class T>
std::vector<T> vtp_array(const std::string& file, const std::string& name) {
  const auto decl = file.find("Name=\"" + name + "\"");
  REQUIRE(decl != std::string::npos);
  const auto off = file.find("offset=\"", decl);
  REQUIRE(off != std::string::npos);
  const std::size_t offset = std::stoull(file.substr(off + 8));
  const auto start = file.find("<AppendedData encoding=\"raw\">\n_");
  REQUIRE(start != std::string::npos);
  const char* block = file.data() + start + std::string("<AppendedData encoding=\"raw\">\n_").size() + offset;
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, block, sizeof bytes);
  REQUIRE(bytes % sizeof(T) == 0);
  std::vector<T> v(bytes / sizeof(T));
  if (bytes) std::memcpy(v.data(), block + sizeof bytes, bytes);
  return v;
}
std::string whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST_CASE("VTK XML: particles, polygons and a series, binary and appended, read back to the bit") {
  gd::test::temp_dir tmp;
  gd::particles p;
  for (int i = 0; i < 4; ++i)
    p.add({.id = 10 + i, .type = 1 + i % 2, .radius = 1.25e-3, .mass = 1e-5,
           .position = {0.1 / 3 * i, 0.01 * i + 1e-17, 0.002 + 0.001 * i}, .velocity = {0, 0.5 * i, -1.0 / 7}});
  const std::vector<double> fmag{1.5, 2.5, 3.5, 4.5};
  gd::io::write_vtp_particles(tmp.file("frame.vtp"), p, 0.125, {{"f_mag", &fmag}});
  const std::string f = whole_file(tmp.file("frame.vtp"));
  CHECK(f.find("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">") !=
        std::string::npos);
  CHECK(f.find("NumberOfPoints=\"4\" NumberOfVerts=\"4\"") != std::string::npos);
  CHECK(vtp_array<double>(f, "TimeValue") == std::vector<double>{0.125});
  const auto x = vtp_array<double>(f, "Points");
  REQUIRE(x.size() == 12);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(x[3 * i] == p.position(i).x);  // the doubles themselves, not a printed rounding
    CHECK(x[3 * i + 1] == p.position(i).y);
    CHECK(x[3 * i + 2] == p.position(i).z);
  }
  CHECK(vtp_array<std::int64_t>(f, "id") == std::vector<std::int64_t>{10, 11, 12, 13});
  CHECK(vtp_array<std::int32_t>(f, "type") == std::vector<std::int32_t>{1, 2, 1, 2});
  CHECK(vtp_array<std::int64_t>(f, "offsets") == std::vector<std::int64_t>{1, 2, 3, 4});
  CHECK(vtp_array<double>(f, "velocity")[4] == 0.5);
  CHECK(vtp_array<double>(f, "velocity")[5] == -1.0 / 7);
  CHECK(vtp_array<double>(f, "f_mag") == fmag);
  const std::vector<double> short_column{1};
  CHECK_THROWS_WITH_AS(gd::io::write_vtp_particles(tmp.file("bad.vtp"), p, 0, {{"short", &short_column}}),
                       doctest::Contains("'short' has 1 values for 4 particles"), gd::configuration_error);

  // the channel's floor and an end wall as labelled rectangles
  const std::vector<gd::io::vtk_polygon> walls{gd::io::axis_rectangle(2, 0.0, {0, 0, 0}, {0.02, 0.3, 0}, 0),
                                               gd::io::axis_rectangle(1, 0.3, {0, 0, 0}, {0.02, 0, 0.1}, 1)};
  gd::io::write_vtp_polygons(tmp.file("walls.vtp"), walls, 0.0, "wall");
  const std::string w = whole_file(tmp.file("walls.vtp"));
  CHECK(w.find("NumberOfPoints=\"8\"") != std::string::npos);
  CHECK(w.find("NumberOfPolys=\"2\"") != std::string::npos);
  CHECK(vtp_array<std::int64_t>(w, "offsets") == std::vector<std::int64_t>{4, 8});
  CHECK(vtp_array<std::int32_t>(w, "wall") == std::vector<std::int32_t>{0, 1});
  const auto corners = vtp_array<double>(w, "Points");
  REQUIRE(corners.size() == 24);
  CHECK(corners[12 + 1] == 0.3);  // the end wall at y = 0.3: every corner
  CHECK(corners[12 + 7] == 0.3);
  CHECK(corners[2 * 3 + 0] == 0.02);  // the floor's far corner
  CHECK(corners[2 * 3 + 1] == 0.3);
  CHECK_THROWS_AS(gd::io::write_vtp_polygons(tmp.file("w2.vtp"), {{{{0, 0, 0}, {1, 0, 0}}, 3}}, 0),
                  gd::configuration_error);
  CHECK_THROWS_AS(gd::io::axis_rectangle(3, 0, {}, {}, 0), gd::configuration_error);

  // the series, written out after every entry, names with XML's characters escaped
  gd::io::pvd_series s(tmp.file("frames.pvd"));
  s.add(0.0, "walls.vtp", 1);
  s.add(0.125, "frame.vtp");
  s.add(0.25, "a&b \"frame\".vtp");
  const std::string pvd = whole_file(tmp.file("frames.pvd"));
  CHECK(pvd.find("<DataSet timestep=\"0.125\" group=\"\" part=\"0\" file=\"frame.vtp\"/>") != std::string::npos);
  CHECK(pvd.find("<DataSet timestep=\"0\" group=\"\" part=\"1\" file=\"walls.vtp\"/>") != std::string::npos);
  CHECK(pvd.find("file=\"a&amp;b &quot;frame&quot;.vtp\"") != std::string::npos);
  CHECK(pvd.find("</Collection>\n</VTKFile>\n") != std::string::npos);
  // a resumed run carries the series on: the earlier entries kept, in order
  {
    gd::io::pvd_series resumed(tmp.file("frames.pvd"), true);
    CHECK(resumed.size() == 3);
    CHECK(resumed.has("a&b \"frame\".vtp"));
    resumed.add(0.5, "later.vtp");
  }
  const std::string carried = whole_file(tmp.file("frames.pvd"));
  CHECK(carried.find(pvd.substr(0, pvd.find("</Collection>"))) == 0);
  CHECK(carried.find("timestep=\"0.5\" group=\"\" part=\"0\" file=\"later.vtp\"") != std::string::npos);
  CHECK(gd::io::pvd_series(tmp.file("new.pvd"), true).size() == 0);
  CHECK_THROWS_AS(gd::io::write_vtp_particles(tmp.file("no/such/dir/x.vtp"), p, 0), gd::io_error);
}

TEST_CASE("dumps: gzip-compressed on write and read, LAMMPS' UNITS and TIME headers, tilted boxes refused") {
  gd::test::temp_dir tmp;
  gd::particles p;
  for (int i = 0; i < 6; ++i)
    p.add({.id = i + 1, .radius = 1.25e-3, .mass = 2e-5, .position = {0.001 * i, 0.01 / 3 * i, 0.002 + 1e-3 * i},
           .velocity = {0, -0.1 * i, 1.0 / 3}});
  const gd::domain d = gd::domain::channel(0.02, 0.3);
  for (const std::string name : {"plain.dump", "packed.dump.gz"}) {
    gd::io::dump_writer w(tmp.file(name));
    w.write(p, d, 10);
    w.write(p, d, 20);
    w.close();
  }
  // a real gzip stream: its magic bytes
  std::ifstream gz(tmp.file("packed.dump.gz"), std::ios::binary);
  unsigned char magic[2] = {0, 0};
  gz.read(reinterpret_cast<char*>(magic), 2);
  CHECK(magic[0] == 0x1f);
  CHECK(magic[1] == 0x8b);
  const auto plain = gd::io::read_dump(tmp.file("plain.dump"));
  const auto packed = gd::io::read_dump(tmp.file("packed.dump.gz"));
  REQUIRE(packed.size() == 2);
  REQUIRE(plain.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(packed[k].timestep == plain[k].timestep);
    CHECK(packed[k].columns == plain[k].columns);
    CHECK(packed[k].values == plain[k].values);
  }
  CHECK(gd::io::read_last_frame(tmp.file("packed.dump.gz")).timestep == 20);

  // not gzip data behind a .gz name: refused, named, not read as no frames
  { std::ofstream(tmp.file("bad.dump.gz")) << "ITEM: TIMESTEP\n0\n"; }
  CHECK_THROWS_WITH_AS(gd::io::read_dump(tmp.file("bad.dump.gz")), doctest::Contains("bad.dump.gz"), gd::io_error);
  CHECK_THROWS_WITH_AS(gd::io::read_dump(tmp.file("none.dump.gz")), doctest::Contains("cannot open"), gd::io_error);
  // a name with a quote and a space goes to gzip as an argument, not through a shell
  {
    gd::io::dump_writer w(tmp.file("it's a dump.gz"));
    w.write(p, d, 30);
    w.close();
  }
  CHECK(gd::io::read_last_frame(tmp.file("it's a dump.gz")).timestep == 30);

  // dump_modify units yes time yes: ITEM: UNITS and ITEM: TIME before the timestep
  {
    std::ofstream f(tmp.file("lammps.dump"));
    f << "ITEM: UNITS\nsi\nITEM: TIME\n0.0125\nITEM: TIMESTEP\n2500\nITEM: NUMBER OF ATOMS\n1\n"
         "ITEM: BOX BOUNDS pp pp ff\n0 0.02\n0 0.3\n0 0.1\nITEM: ATOMS id radius mass x y z\n1 0.00125 2e-05 0.01 0.1 0.05\n"
         "ITEM: UNITS\nsi\nITEM: TIME\n0.025\nITEM: TIMESTEP\n5000\nITEM: NUMBER OF ATOMS\n1\n"
         "ITEM: BOX BOUNDS pp pp ff\n0 0.02\n0 0.3\n0 0.1\nITEM: ATOMS id radius mass x y z\n1 0.00125 2e-05 0.01 0.1 0.04\n";
  }
  const auto lammps = gd::io::read_dump(tmp.file("lammps.dump"));
  REQUIRE(lammps.size() == 2);
  CHECK(lammps[0].units == "si");
  REQUIRE(lammps[1].time.has_value());
  CHECK(*lammps[1].time == 0.025);
  CHECK(lammps[1].timestep == 5000);
  CHECK(lammps[1].at(0, 5) == 0.04);
  CHECK_FALSE(plain[0].time.has_value());
  {
    std::ofstream f(tmp.file("tilted.dump"));
    f << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS xy xz yz pp pp pp\n0 1 0\n0 1 0\n0 1 0\n"
         "ITEM: ATOMS id x y z\n";
  }
  CHECK_THROWS_WITH_AS(gd::io::read_dump(tmp.file("tilted.dump")), doctest::Contains("triclinic box"), gd::io_error);
}
