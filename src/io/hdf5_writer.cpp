#include "io/hdf5_writer.hpp"

#include <stdexcept>

#include "cohort/io/run_writer.hpp"

#if COHORT_HAVE_HDF5
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#endif

namespace cohort {

#if !COHORT_HAVE_HDF5

struct Hdf5RunFile::Impl {};

bool hdf5_built() { return false; }

Hdf5RunFile::Hdf5RunFile(const std::filesystem::path& /*path*/, const Model& /*model*/,
                         int /*compression*/) {
  throw std::runtime_error(
      "this cohort was built without HDF5 (configure with libhdf5-dev installed and "
      "-DCOHORT_WITH_HDF5=ON); use --format csv");
}
Hdf5RunFile::~Hdf5RunFile() = default;
void Hdf5RunFile::append_sample(const State& /*s*/) {}
void Hdf5RunFile::append_agent_metrics(std::span<const double> /*formation*/,
                                       std::span<const double> /*containment*/) {}
void Hdf5RunFile::append_metrics(std::span<const std::optional<double>> /*row*/) {}
void Hdf5RunFile::close() {}

#else

namespace {

// A chunk holds about this many values (512 KiB of doubles): big enough for deflate to find
// the repeats across samples, small enough that a reader slicing one agent reads little.
constexpr hsize_t kChunkValues = 65536;

// One HDF5 handle, closed by its own close function.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  hid_t get() const { return id_; }
  herr_t reset() {
    herr_t status = 0;
    if (id_ >= 0 && close_ != nullptr) status = close_(id_);
    id_ = -1;
    return status;
  }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

// One extendible dataset of `width` values per row ((rows) when width is 0, (rows, width)
// otherwise), with a buffer of whole chunks: rows are written a chunk at a time.
struct Column {
  Handle dataset;
  hsize_t width = 0;  // 0: one-dimensional
  bool integer = false;
  hsize_t chunk_rows = 1;
  hsize_t written = 0;  // rows in the file
  hsize_t buffered = 0;
  std::vector<double> real;          // [chunk_rows * max(width, 1)]
  std::vector<std::int64_t> counts;  // the same, for an integer column
};

}  // namespace

struct Hdf5RunFile::Impl {
  std::filesystem::path path;
  const Model* model = nullptr;
  Handle file;
  std::vector<Column> trajectory;  // t, x, y, z, vx, vy, vz, yaw
  std::vector<Column> agent_metrics;
  std::vector<Column> metrics;  // kMetricsColumns order
  std::vector<char> unicycle;   // [N]
  int compression = 1;          // deflate level, 0 = none

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("cannot write " + path.string() + ": " + what);
  }

  void check(herr_t status, const char* what) const {
    if (status < 0) fail(what);
  }

  hid_t check_id(hid_t id, const char* what) const {
    if (id < 0) fail(what);
    return id;
  }

  Handle group(const char* name) {
    return {
        check_id(H5Gcreate2(file.get(), name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "H5Gcreate2"),
        H5Gclose};
  }

  void string_attribute(hid_t object, const char* name, const std::string& value) {
    // Variable-length UTF-8: h5py reads it as str, MATLAB's h5readatt as a char array.
    const Handle type(check_id(H5Tcopy(H5T_C_S1), "H5Tcopy"), H5Tclose);
    check(H5Tset_size(type.get(), H5T_VARIABLE), "H5Tset_size");
    check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "H5Tset_cset");
    const Handle space(check_id(H5Screate(H5S_SCALAR), "H5Screate"), H5Sclose);
    const Handle attribute(
        check_id(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                 "H5Acreate2"),
        H5Aclose);
    const char* text = value.c_str();
    check(H5Awrite(attribute.get(), type.get(), &text), "H5Awrite");
  }

  template <class T>
  void number_attribute(hid_t object, const char* name, hid_t file_type, hid_t memory_type,
                        T value) {
    const Handle space(check_id(H5Screate(H5S_SCALAR), "H5Screate"), H5Sclose);
    const Handle attribute(
        check_id(H5Acreate2(object, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                 "H5Acreate2"),
        H5Aclose);
    check(H5Awrite(attribute.get(), memory_type, &value), "H5Awrite");
  }

  Column column(hid_t parent, const char* name, hsize_t width, bool integer, const char* units,
                const std::string& description) {
    Column c;
    c.width = width;
    c.integer = integer;
    const hsize_t per_row = std::max<hsize_t>(1, width);
    c.chunk_rows = std::max<hsize_t>(1, kChunkValues / per_row);
    const int rank = width == 0 ? 1 : 2;
    const hsize_t dims[2] = {0, width};
    const hsize_t max_dims[2] = {H5S_UNLIMITED, width};
    const hsize_t chunk[2] = {c.chunk_rows, std::min(width, kChunkValues)};
    const Handle space(check_id(H5Screate_simple(rank, dims, max_dims), "H5Screate_simple"),
                       H5Sclose);
    const Handle properties(check_id(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate"), H5Pclose);
    check(H5Pset_chunk(properties.get(), rank, chunk), "H5Pset_chunk");
    // The byte shuffle puts the doubles' slowly varying sign and exponent bytes side by side,
    // which is most of what deflate finds.
    if (compression > 0) check(H5Pset_shuffle(properties.get()), "H5Pset_shuffle");
    if (compression > 0) {
      check(H5Pset_deflate(properties.get(), static_cast<unsigned>(compression)), "H5Pset_deflate");
    }
    // Every chunk is written whole: filling it first would be wasted work.
    check(H5Pset_fill_time(properties.get(), H5D_FILL_TIME_NEVER), "H5Pset_fill_time");
    if (!integer) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      check(H5Pset_fill_value(properties.get(), H5T_NATIVE_DOUBLE, &nan), "H5Pset_fill_value");
    }
    c.dataset = {check_id(H5Dcreate2(parent, name, integer ? H5T_STD_I64LE : H5T_IEEE_F64LE,
                                     space.get(), H5P_DEFAULT, properties.get(), H5P_DEFAULT),
                          "H5Dcreate2"),
                 H5Dclose};
    string_attribute(c.dataset.get(), "units", units);
    string_attribute(c.dataset.get(), "description", description);
    if (integer) {
      c.counts.resize(c.chunk_rows * per_row);
    } else {
      c.real.resize(c.chunk_rows * per_row);
    }
    return c;
  }

  void strings(hid_t parent, const char* name, const std::vector<std::string>& values,
               const std::string& description) {
    const Handle type(check_id(H5Tcopy(H5T_C_S1), "H5Tcopy"), H5Tclose);
    check(H5Tset_size(type.get(), H5T_VARIABLE), "H5Tset_size");
    check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "H5Tset_cset");
    const hsize_t n = values.size();
    const Handle space(check_id(H5Screate_simple(1, &n, nullptr), "H5Screate_simple"), H5Sclose);
    const Handle dataset(check_id(H5Dcreate2(parent, name, type.get(), space.get(), H5P_DEFAULT,
                                             H5P_DEFAULT, H5P_DEFAULT),
                                  "H5Dcreate2"),
                         H5Dclose);
    std::vector<const char*> pointers;
    pointers.reserve(values.size());
    for (const std::string& v : values) pointers.push_back(v.c_str());
    if (n > 0) {
      check(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data()),
            "H5Dwrite");
    }
    string_attribute(dataset.get(), "description", description);
  }

  // Writes the buffered rows after the rows in the file.
  void flush(Column& c) {
    if (c.buffered == 0) return;
    const int rank = c.width == 0 ? 1 : 2;
    const hsize_t extent[2] = {c.written + c.buffered, c.width};
    check(H5Dset_extent(c.dataset.get(), extent), "H5Dset_extent");
    const Handle file_space(check_id(H5Dget_space(c.dataset.get()), "H5Dget_space"), H5Sclose);
    const hsize_t start[2] = {c.written, 0};
    const hsize_t count[2] = {c.buffered, c.width};
    check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr),
          "H5Sselect_hyperslab");
    const Handle memory_space(check_id(H5Screate_simple(rank, count, nullptr), "H5Screate_simple"),
                              H5Sclose);
    const herr_t status = c.integer
                              ? H5Dwrite(c.dataset.get(), H5T_NATIVE_INT64, memory_space.get(),
                                         file_space.get(), H5P_DEFAULT, c.counts.data())
                              : H5Dwrite(c.dataset.get(), H5T_NATIVE_DOUBLE, memory_space.get(),
                                         file_space.get(), H5P_DEFAULT, c.real.data());
    check(status, "H5Dwrite");
    c.written += c.buffered;
    c.buffered = 0;
  }

  // The next row's slot in the column's buffer (flushing a full buffer first).
  double* next_row(Column& c) {
    if (c.buffered == c.chunk_rows) flush(c);
    return c.real.data() + c.buffered++ * std::max<hsize_t>(1, c.width);
  }
};

bool hdf5_built() { return true; }

Hdf5RunFile::Hdf5RunFile(const std::filesystem::path& path, const Model& model, int compression)
    : impl_(std::make_unique<Impl>()) {
  Impl& f = *impl_;
  if (compression < 0 || compression > 9) f.fail("the deflate level must be in [0, 9]");
  f.compression = compression;
  f.path = path;
  f.model = &model;
  // Errors are reported by the exception this class throws, not on stderr by the library.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (compression > 0 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0)
    f.fail("this libhdf5 has no deflate filter");
  f.file = {
      f.check_id(H5Fcreate(path.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT), "H5Fcreate"),
      H5Fclose};
  const hid_t root = f.file.get();
  const auto n = static_cast<hsize_t>(model.agent_count);
  f.string_attribute(root, "format", "cohort-run/1");
  f.string_attribute(root, "scenario", model.spec.name);
  f.number_attribute(root, "seed", H5T_STD_U64LE, H5T_NATIVE_UINT64,
                     static_cast<std::uint64_t>(model.spec.seed));
  f.number_attribute(root, "dt", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, model.spec.dt);
  f.number_attribute(root, "trajectory_every", H5T_STD_I64LE, H5T_NATIVE_INT64,
                     static_cast<std::int64_t>(model.spec.output.trajectory_every));
  f.number_attribute(root, "agents", H5T_STD_I64LE, H5T_NATIVE_INT64,
                     static_cast<std::int64_t>(model.agent_count));

  // /agents: who the columns of the (S, N) datasets are.
  {
    const Handle agents = f.group("agents");
    std::vector<std::string> roles, kinds;
    for (int i = 0; i < model.agent_count; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      roles.emplace_back(to_string(model.agents[ui].role));
      kinds.push_back(model.kind_names[model.kind[ui]]);
      const DynamicsSpec* d = model.agents[ui].dynamics();
      f.unicycle.push_back(d != nullptr && d->type == DynamicsType::kUnicycle ? 1 : 0);
    }
    f.strings(agents.get(), "id", model.ids.to_vector(),
              "the agent of each column (trajectory.csv's id)");
    f.strings(agents.get(), "role", roles, "target, leader or follower");
    f.strings(agents.get(), "kind", kinds, "the agent's kind (scenario `kinds:`)");
  }

  // /trajectory: trajectory.csv as (sample, agent) arrays.
  {
    const Handle g = f.group("trajectory");
    f.trajectory.push_back(f.column(g.get(), "t", 0, false, "s", "time of each sample"));
    static constexpr std::array<std::array<const char*, 3>, 6> kColumns = {{
        {"x", "m", "position x [sample, agent]"},
        {"y", "m", "position y [sample, agent]"},
        {"z", "m", "position z [sample, agent]"},
        {"vx", "m/s", "velocity x [sample, agent]"},
        {"vy", "m/s", "velocity y [sample, agent]"},
        {"vz", "m/s", "velocity z [sample, agent]"},
    }};
    for (const auto& [name, units, description] : kColumns)
      f.trajectory.push_back(f.column(g.get(), name, n, false, units, description));
    f.trajectory.push_back(
        f.column(g.get(), "yaw", n, false, "rad",
                 "heading of a unicycle (not wrapped) [sample, agent]; NaN for other dynamics"));
  }

  // /agent_metrics: agent_metrics.csv on the trajectory's grid.
  {
    const Handle g = f.group("agent_metrics");
    f.agent_metrics.push_back(
        f.column(g.get(), "formation_error", n, false, "m",
                 "slot error (2) of each agent [sample, agent]; NaN: no slot"));
    f.agent_metrics.push_back(
        f.column(g.get(), "containment_error", n, false, "m",
                 "distance to its leaders' hull (4) [sample, agent]; NaN: not contained"));
  }

  // /metrics: metrics.csv, one dataset per column.
  {
    const Handle g = f.group("metrics");
    struct Spec {
      const char* units;
      bool integer;
      const char* description;
    };
    static constexpr Spec kSpecs[kMetricsColumns.size()] = {
        {"s", false, "time"},
        {"m", false, "formation error (3), 2-norm over the slots"},
        {"m", false, "containment error (12), 2-norm of the followers' hull distances"},
        {"m", false, "minimum effective distance to an obstacle (19); NaN: no obstacle"},
        {"m", false, "minimum effective distance between agents (23); NaN: one agent"},
        {"m", false, "2-norm of the distributed formation errors xi (7)"},
        {"m", false, "2-norm of the containment errors zeta (13)"},
        {"1", true, "followers inside their leaders' hull"},
        {"1", true, "APF forces capped this step"},
        {"1", false, "formation scale (10)-(11)"},
        {"1", true, "agents whose safety filter changed the command"},
    };
    for (std::size_t c = 0; c < kMetricsColumns.size(); ++c) {
      f.metrics.push_back(f.column(g.get(), kMetricsColumns[c], 0, kSpecs[c].integer,
                                   kSpecs[c].units, kSpecs[c].description));
    }
  }
}

Hdf5RunFile::~Hdf5RunFile() = default;

void Hdf5RunFile::append_sample(const State& s) {
  Impl& f = *impl_;
  *f.next_row(f.trajectory[0]) = s.t;
  const std::size_t n = s.position.size();
  double* x = f.next_row(f.trajectory[1]);
  double* y = f.next_row(f.trajectory[2]);
  double* z = f.next_row(f.trajectory[3]);
  double* vx = f.next_row(f.trajectory[4]);
  double* vy = f.next_row(f.trajectory[5]);
  double* vz = f.next_row(f.trajectory[6]);
  double* yaw = f.next_row(f.trajectory[7]);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    // -0 as 0, as the CSV writes it, so both formats hold the same numbers.
    x[i] = s.position[i].x + 0.0;
    y[i] = s.position[i].y + 0.0;
    z[i] = s.position[i].z + 0.0;
    vx[i] = s.velocity[i].x + 0.0;
    vy[i] = s.velocity[i].y + 0.0;
    vz[i] = s.velocity[i].z + 0.0;
    yaw[i] = f.unicycle[i] != 0 ? s.heading[i] + 0.0 : nan;
  }
}

void Hdf5RunFile::append_agent_metrics(std::span<const double> formation,
                                       std::span<const double> containment) {
  Impl& f = *impl_;
  std::copy(formation.begin(), formation.end(), f.next_row(f.agent_metrics[0]));
  std::copy(containment.begin(), containment.end(), f.next_row(f.agent_metrics[1]));
}

void Hdf5RunFile::append_metrics(std::span<const std::optional<double>> row) {
  Impl& f = *impl_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t c = 0; c < row.size() && c < f.metrics.size(); ++c) {
    Column& col = f.metrics[c];
    if (col.integer) {
      if (col.buffered == col.chunk_rows) f.flush(col);
      col.counts[col.buffered++] = static_cast<std::int64_t>(row[c].value_or(0.0));
    } else {
      *f.next_row(col) = row[c] ? *row[c] + 0.0 : nan;
    }
  }
}

void Hdf5RunFile::close() {
  Impl& f = *impl_;
  if (f.file.get() < 0) return;
  for (auto* columns : {&f.trajectory, &f.agent_metrics, &f.metrics}) {
    for (Column& c : *columns) {
      f.flush(c);
      f.check(c.dataset.reset(), "H5Dclose");
    }
  }
  f.check(H5Fflush(f.file.get(), H5F_SCOPE_GLOBAL), "H5Fflush");
  f.check(f.file.reset(), "H5Fclose");
}

#endif

}  // namespace cohort
