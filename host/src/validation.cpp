#include "hycol/validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <atomic>
#include <mutex>

#include "hycol/bodies.hpp"
#include "hycol/collision_scene.hpp"
#include "hycol/error.hpp"
#include "hycol/kinematics.hpp"
#include "hycol/loop/gateway.h"
#include "hycol/parallel.hpp"

namespace hycol {
namespace {

constexpr std::uint64_t kChunk = 1024;
constexpr double kTrajectoryNear = 0.05;  // m or rad: check_trajectory's exact mesh distances

struct PairBodies {
  int a = -1, b = -1;  // indices into the collision bodies
};

struct ChunkCounts {
  std::vector<PairValidation> pairs;
  std::uint64_t colliding = 0, missed = 0, free = 0, flagged_free = 0;
  std::vector<MissedExample> examples;
};

// The body pairs of a model: a cover's capsule pairs share their body pair's
// name (safety_model.hpp), and a body pair's distance is the least of them.
struct BodyPairs {
  std::vector<std::string> names;       // first-appearance order
  std::vector<std::string> classes;     // "capsule" | "joint_space", per name
  std::vector<std::size_t> of_model_pair;

  BodyPairs(const std::vector<std::string>& model_names, std::size_t capsule_pairs) {
    std::map<std::string, std::size_t> index;
    for (std::size_t p = 0; p < model_names.size(); ++p) {
      const auto [it, inserted] = index.emplace(model_names[p], names.size());
      if (inserted) {
        names.push_back(model_names[p]);
        classes.push_back(p < capsule_pairs ? "capsule" : "joint_space");
      }
      of_model_pair.push_back(it->second);
    }
  }
  void reduce(const std::vector<double>& model_distance, std::vector<double>& distance) const {
    distance.assign(names.size(), std::numeric_limits<double>::infinity());
    for (std::size_t p = 0; p < model_distance.size(); ++p)
      distance[of_model_pair[p]] = std::min(distance[of_model_pair[p]], model_distance[p]);
  }
};

int body_named(const Model& model, const std::vector<Body>& bodies, const std::string& name,
               const std::string& pair) {
  for (std::size_t b = 0; b < bodies.size(); ++b)
    if (model.links[static_cast<std::size_t>(bodies[b].link)].name == name) return static_cast<int>(b);
  throw InputError("model pair '" + pair + "': body '" + name + "' has no collision geometry in the URDF");
}

}  // namespace

ValidationResult validate_model(const Robot& robot, const SafetyModelDescription& d, const ValidationOptions& options,
                                const ValidationProgress& progress) {
  const Model& model = robot.model;
  const FirmwareModel fw(d, options.path);
  const std::vector<Body> bodies = collision_bodies(model);
  const BodyPairs body_pairs(fw.pair_names(), d.capsule_pairs.size());
  const std::vector<std::string>& names = body_pairs.names;
  std::vector<PairBodies> pair_bodies;
  for (const std::string& name : names) {
    const std::size_t bar = name.find('|');
    if (bar == std::string::npos) throw InputError("model pair '" + name + "': not of the form A|B");
    pair_bodies.push_back({body_named(model, bodies, name.substr(0, bar), name),
                           body_named(model, bodies, name.substr(bar + 1), name)});
  }
  if (static_cast<std::size_t>(model.nq()) != d.joint_names.size())
    throw InputError(d.config_path + ": the model has " + std::to_string(d.joint_names.size()) +
                     " joints, the URDF " + std::to_string(model.nq()));

  const std::uint64_t chunks = (options.samples + kChunk - 1) / kChunk;
  std::vector<ChunkCounts> per_chunk(chunks);
  const CollisionModel cmodel(model);
  const unsigned threads = thread_count(options.threads, chunks);
  std::atomic<std::uint64_t> next{0}, done{0};
  std::mutex failure_mutex;
  std::string failure;

  auto worker = [&]() {
    try {
      CollisionData cdata(cmodel);
      Data data(model);
      FirmwareModel::Scratch scratch(fw);
      Eigen::VectorXd q(model.nq());
      std::vector<double> model_distance(fw.pair_count()), distance;
      for (std::uint64_t chunk = next++; chunk < chunks; chunk = next++) {
        std::mt19937_64 rng = chunk_generator(options.seed, chunk);
        ChunkCounts& c = per_chunk[chunk];
        c.pairs.resize(names.size());
        const std::uint64_t first = chunk * kChunk, last = std::min(options.samples, first + kChunk);
        for (std::uint64_t s = first; s < last; ++s) {
          for (int i = 0; i < model.nq(); ++i) {
            const Interval& r = model.sampling_range[static_cast<std::size_t>(i)];
            q[i] = r.lower + (r.upper - r.lower) * uniform01(rng);
          }
          fw.distances(q.data(), scratch, model_distance.data());
          body_pairs.reduce(model_distance, distance);
          forward_kinematics(model, data, q);
          cdata.update(data);
          bool any_hit = false, any_flag = false;
          std::size_t flags = 0, last_flagged = 0;
          for (std::size_t p = 0; p < names.size(); ++p) {
            const Body& A = bodies[static_cast<std::size_t>(pair_bodies[p].a)];
            const Body& B = bodies[static_cast<std::size_t>(pair_bodies[p].b)];
            const bool hit = collide_elements(cdata, A.elements, B.elements);
            const bool flagged = distance[p] <= 0.0;
            PairValidation& pv = c.pairs[p];
            any_hit = any_hit || hit;
            any_flag = any_flag || flagged;
            if (flagged) {
              ++flags;
              last_flagged = p;
            }
            if (hit) {
              ++pv.collisions;
              if (!flagged) {
                ++pv.missed;
                ++c.missed;
                if (c.examples.size() < options.max_examples)
                  c.examples.push_back({names[p], s, std::vector<double>(q.data(), q.data() + q.size())});
              }
            } else {
              ++pv.free;
              pv.flagged_free += flagged;
            }
          }
          if (any_hit) {
            ++c.colliding;
          } else {
            ++c.free;
            c.flagged_free += any_flag;
            for (std::size_t p = 0; p < names.size(); ++p) c.pairs[p].flagged_robot_free += distance[p] <= 0.0;
            if (flags == 1) ++c.pairs[last_flagged].sole_flagged_robot_free;
          }
        }
        done += last - first;
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (failure.empty()) failure = e.what();
      next = chunks;
    }
  };
  run_parallel(
      threads, [&](unsigned) { worker(); },
      [&]() {
        if (progress) progress(done, options.samples);
      });
  if (!failure.empty()) throw RuntimeFailure("validate: " + failure);
  if (progress) progress(options.samples, options.samples);

  // Reduced in chunk order: the same result whatever thread ran what.
  ValidationResult result;
  result.robot = d.name;
  result.options = options;
  result.tables_crc32 = fw.crc32();
  result.pairs.resize(names.size());
  for (std::size_t p = 0; p < names.size(); ++p) {
    result.pairs[p].name = names[p];
    result.pairs[p].cls = body_pairs.classes[p];
    for (const SafetyJointSpacePair& jp : d.joint_space_pairs)
      if (jp.name == names[p]) result.pairs[p].offset_kind = jp.offset_kind;
  }
  for (const ChunkCounts& c : per_chunk) {
    result.colliding += c.colliding;
    result.missed += c.missed;
    result.free += c.free;
    result.flagged_free += c.flagged_free;
    for (std::size_t p = 0; p < c.pairs.size(); ++p) {
      PairValidation& r = result.pairs[p];
      r.collisions += c.pairs[p].collisions;
      r.missed += c.pairs[p].missed;
      r.free += c.pairs[p].free;
      r.flagged_free += c.pairs[p].flagged_free;
      r.flagged_robot_free += c.pairs[p].flagged_robot_free;
      r.sole_flagged_robot_free += c.pairs[p].sole_flagged_robot_free;
    }
    for (const MissedExample& e : c.examples)
      if (result.missed_examples.size() < options.max_examples) result.missed_examples.push_back(e);
  }
  auto pct = [](std::uint64_t part, std::uint64_t whole) {
    return whole == 0 ? 0.0 : 100.0 * static_cast<double>(part) / static_cast<double>(whole);
  };
  result.lost_range_pct = pct(result.flagged_free, result.free);
  for (PairValidation& p : result.pairs) {
    p.lost_range_pct = pct(p.flagged_free, p.free);
    p.robot_lost_range_pct = pct(p.flagged_robot_free, result.free);
    p.sole_robot_lost_range_pct = pct(p.sole_flagged_robot_free, result.free);
  }
  return result;
}

TrajectoryResult check_trajectory(const Robot& robot, const SafetyModelDescription& d,
                                  const std::vector<std::vector<double>>& rows) {
  const Model& model = robot.model;
  const FirmwareModel fw(d, FirmwarePath::Float);
  const std::vector<Body> bodies = collision_bodies(model);
  const BodyPairs body_pairs(fw.pair_names(), d.capsule_pairs.size());
  const std::vector<std::string>& names = body_pairs.names;
  std::vector<PairBodies> pair_bodies;
  for (const std::string& name : names) {
    const std::size_t bar = name.find('|');
    pair_bodies.push_back({body_named(model, bodies, name.substr(0, bar), name),
                           body_named(model, bodies, name.substr(bar + 1), name)});
  }
  TrajectoryResult result;
  result.pairs.resize(names.size());
  for (std::size_t p = 0; p < names.size(); ++p) {
    result.pairs[p].name = names[p];
    result.pairs[p].min_mesh_distance = result.pairs[p].min_model_distance = std::numeric_limits<double>::infinity();
  }
  const CollisionModel cmodel(model);
  CollisionData cdata(cmodel);
  Data data(model);
  FirmwareModel::Scratch scratch(fw);
  std::vector<double> model_distance(fw.pair_count()), distance;
  Eigen::VectorXd q(model.nq());
  for (const std::vector<double>& row : rows) {
    for (int i = 0; i < model.nq(); ++i) q[i] = row[static_cast<std::size_t>(i)];
    fw.distances(row.data(), scratch, model_distance.data());
    body_pairs.reduce(model_distance, distance);
    forward_kinematics(model, data, q);
    cdata.update(data);
    bool any = false;
    for (std::size_t p = 0; p < names.size(); ++p) {
      const Body& A = bodies[static_cast<std::size_t>(pair_bodies[p].a)];
      const Body& B = bodies[static_cast<std::size_t>(pair_bodies[p].b)];
      TrajectoryPair& tp = result.pairs[p];
      const bool hit = collide_elements(cdata, A.elements, B.elements);
      if (hit && tp.collisions++ == 0) tp.first_collision_row = result.rows;
      any = any || hit;
      // The exact mesh distance (FCL, ~0.5 ms a pair on Solo-12's meshes)
      // only where the model comes within kTrajectoryNear: the capsules
      // contain the meshes, so a capsule pair's model distance is a lower
      // bound of its mesh distance.
      if (hit) {
        tp.min_mesh_distance = 0.0;
      } else if (distance[p] < kTrajectoryNear) {
        tp.min_mesh_distance =
            std::min(tp.min_mesh_distance, std::max(0.0, distance_elements(cdata, A.elements, B.elements).distance));
      }
      tp.min_model_distance = std::min(tp.min_model_distance, distance[p]);
    }
    result.colliding_rows += any;
    ++result.rows;
  }
  return result;
}

namespace {

void split_csv_line(const std::string& line, std::vector<std::string>& cells) {
  cells.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (!cells.empty() && !cells.back().empty() && cells.back().back() == '\r') cells.back().pop_back();
}

}  // namespace

JointTable read_joint_table(const std::string& path, const std::vector<std::string>& joints,
                            const std::string& prefix, const std::string& key_column, bool key_required) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read");
  std::string line;
  if (!std::getline(in, line))
    throw InputError(path + ": empty (expected a header naming " + prefix + "<joint> columns)");
  std::vector<std::string> header;
  split_csv_line(line, header);
  auto find = [&](const std::string& name) -> std::ptrdiff_t {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : it - header.begin();
  };
  std::vector<std::size_t> column;
  for (const std::string& j : joints) {
    const std::ptrdiff_t c = find(prefix + j);
    if (c < 0) throw InputError(path + ":1: no column " + prefix + j);
    column.push_back(static_cast<std::size_t>(c));
  }
  JointTable table;
  std::ptrdiff_t key = -1;
  if (!key_column.empty()) {
    key = find(key_column);
    if (key < 0 && key_required) throw InputError(path + ":1: no column " + key_column);
    if (key >= 0) table.key_name = key_column;
  }
  std::vector<std::string> cells;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty() || line == "\r") continue;
    split_csv_line(line, cells);
    std::vector<double> q;
    q.reserve(column.size());
    for (std::size_t k = 0; k < column.size(); ++k) {
      const std::size_t c = column[k];
      char* end = nullptr;
      const double v = c < cells.size() ? std::strtod(cells[c].c_str(), &end) : 0.0;
      if (c >= cells.size() || end == cells[c].c_str() || *end != '\0' || !std::isfinite(v))
        throw InputError(path + ":" + std::to_string(number) + ": column " + prefix + joints[k] +
                         " is not a number");
      q.push_back(v);
    }
    if (key >= 0) {
      if (static_cast<std::size_t>(key) >= cells.size())
        throw InputError(path + ":" + std::to_string(number) + ": no cell in column " + key_column);
      table.keys.push_back(cells[static_cast<std::size_t>(key)]);
    }
    table.q.push_back(std::move(q));
  }
  if (table.q.empty()) throw InputError(path + ": no rows");
  return table;
}

TrackingResult check_tracking(const SafetyModelDescription& d, const std::string& reference_csv,
                              const std::string& actual_csv) {
  const JointTable reference = read_joint_table(reference_csv, d.joint_names, "q_ref_", "t_us", true);
  const JointTable state = read_joint_table(reference_csv, d.joint_names, "q_ref_", "state", true);
  const JointTable actual = read_joint_table(actual_csv, d.joint_names, "q_", "t_us", true);
  std::map<std::string, std::size_t> actual_row;  // t_us cell -> row
  for (std::size_t r = 0; r < actual.keys.size(); ++r) actual_row.emplace(actual.keys[r], r);
  const FirmwareModel fw(d, FirmwarePath::Float);
  FirmwareModel::Scratch scratch(fw);
  std::vector<double> distance(fw.pair_count());
  const std::size_t capsule_pairs = d.capsule_pairs.size();
  const std::string armed = std::to_string(static_cast<int>(HYCOL_GW_ARMED));
  TrackingResult t;
  t.reference_rows = reference.q.size();
  double sum2 = 0;
  std::uint64_t terms = 0;
  for (std::size_t r = 0; r < reference.q.size(); ++r) {
    if (state.keys[r] != armed) continue;
    const auto at = actual_row.find(reference.keys[r]);
    if (at == actual_row.end()) continue;
    fw.distances(reference.q[r].data(), scratch, distance.data());
    bool free = true;
    for (std::size_t p = 0; p < distance.size() && free; ++p)
      free = distance[p] >= (p < capsule_pairs ? d.capsule_gains.d0 : d.joint_space_gains.d0);
    if (!free) continue;
    ++t.free_rows;
    const std::vector<double>& q = actual.q[at->second];
    for (std::size_t j = 0; j < q.size(); ++j) {
      const double e = std::fabs(q[j] - reference.q[r][j]);
      sum2 += e * e;
      ++terms;
      if (e > t.max_error) {
        t.max_error = e;
        t.max_joint = d.joint_names[j];
        t.max_time = reference.keys[r];
      }
    }
  }
  t.rms_error = terms > 0 ? std::sqrt(sum2 / static_cast<double>(terms)) : 0.0;
  return t;
}

std::vector<std::vector<double>> read_trajectory_csv(const std::string& path, const std::vector<std::string>& joints) {
  return read_joint_table(path, joints).q;
}

}  // namespace hycol
