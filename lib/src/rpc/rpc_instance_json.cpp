#include "rpc/rpc_instance_json.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace cheetah::rpc {
namespace {

// Written with the keys in the order they are set; read as any JSON object.
using Json = nlohmann::ordered_json;

template <class V>
Json vec_json(const V& v) {
  Json a = Json::array();
  for (int j = 0; j < static_cast<int>(v.size()); ++j) a.push_back(static_cast<double>(v[j]));
  return a;
}
Json vec3_list_json(const std::vector<Eigen::Vector3d>& v) {
  Json a = Json::array();
  for (const auto& e : v) a.push_back(vec_json(e));
  return a;
}
Json vec3_table_json(const std::vector<std::vector<Eigen::Vector3d>>& v) {
  Json a = Json::array();
  for (const auto& row : v) a.push_back(vec3_list_json(row));
  return a;
}
Json flags_json(const std::vector<uint8_t>& v) {
  Json a = Json::array();
  for (uint8_t c : v) a.push_back(static_cast<int>(c));
  return a;
}
// Compact; non-finite numbers become null (refused again on reading); bytes that are not UTF-8 (an instance
// name) are replaced rather than thrown on.
std::string dump(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n"; }

// Parses `text` into `root`; on failure the message says "JSON" and where the text went wrong.
bool parse(const std::string& text, Json* root, std::string* error) {
  try {
    *root = Json::parse(text);
    return true;
  } catch (const Json::exception& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line 1, column 5: ..." (or out_of_range.406
    // "number overflow parsing '1E999'": a number no double holds); keep what follows the bracket.
    std::string what = e.what();
    const size_t at = what.find("] ");
    *error = "JSON: " + (at == std::string::npos ? what : what.substr(at + 2));
    return false;
  }
}

// Reading with the key path in every message.
struct Reader {
  std::string* error;
  bool fail(const std::string& path, const std::string& what) {
    *error = "key '" + path + "': " + what;
    return false;
  }
  // `obj` is known to be an object (checked by the caller through `object`).
  const Json* get(const Json& obj, const std::string& key, const std::string& path) {
    const auto it = obj.find(key);
    if (it == obj.end()) {
      fail(path + key, "missing");
      return nullptr;
    }
    return &*it;
  }
  bool object(const Json* v, const std::string& path) {
    if (!v) return false;
    if (!v->is_object()) return fail(path, "must be an object");
    return true;
  }
  bool num(const Json* v, const std::string& path, double* out) {
    if (!v) return false;
    if (!v->is_number()) return fail(path, "must be a finite number");
    const double d = v->get<double>();
    if (!std::isfinite(d)) return fail(path, "must be a finite number");
    *out = d;
    return true;
  }
  bool integer(const Json* v, const std::string& path, int* out) {
    double d = 0.0;
    if (!num(v, path, &d)) return false;
    if (d != std::floor(d) || std::fabs(d) > 1e9) return fail(path, "must be an integer");
    *out = static_cast<int>(d);
    return true;
  }
  bool array(const Json* v, const std::string& path, int size) {
    if (!v) return false;
    if (!v->is_array()) return fail(path, "must be an array");
    if (size >= 0 && static_cast<int>(v->size()) != size)
      return fail(path, "must have " + std::to_string(size) + " entries, has " + std::to_string(v->size()));
    return true;
  }
  template <int D>
  bool vec(const Json* v, const std::string& path, Eigen::Matrix<double, D, 1>* out) {
    if (!array(v, path, D)) return false;
    for (int j = 0; j < D; ++j)
      if (!num(&(*v)[j], path + "[" + std::to_string(j) + "]", &(*out)[j])) return false;
    return true;
  }
  bool vec3_list(const Json* v, const std::string& path, int size, std::vector<Eigen::Vector3d>* out) {
    if (!array(v, path, size)) return false;
    out->resize(v->size());
    for (size_t i = 0; i < v->size(); ++i)
      if (!vec<3>(&(*v)[i], path + "[" + std::to_string(i) + "]", &(*out)[i])) return false;
    return true;
  }
  bool vec3_table(const Json* v, const std::string& path, int rows, int cols,
                  std::vector<std::vector<Eigen::Vector3d>>* out) {
    if (!array(v, path, rows)) return false;
    out->resize(v->size());
    for (size_t k = 0; k < v->size(); ++k)
      if (!vec3_list(&(*v)[k], path + "[" + std::to_string(k) + "]", cols, &(*out)[k])) return false;
    return true;
  }
  bool flags(const Json* v, const std::string& path, int size, std::vector<uint8_t>* out) {
    if (!array(v, path, size)) return false;
    out->resize(v->size());
    for (size_t i = 0; i < v->size(); ++i) {
      int b = 0;
      if (!integer(&(*v)[i], path + "[" + std::to_string(i) + "]", &b)) return false;
      if (b != 0 && b != 1) return fail(path + "[" + std::to_string(i) + "]", "must be 0 or 1");
      (*out)[i] = static_cast<uint8_t>(b);
    }
    return true;
  }
};

}  // namespace

std::string instance_to_json(const RpcInstance& inst) {
  const RpcProblem& p = inst.problem;
  Json root = Json::object();
  root["format"] = "cheetah-rpc-instance-1";
  root["name"] = inst.name;
  root["num_legs"] = p.num_legs;
  root["dt"] = vec_json(p.dt);
  Json contact = Json::array();
  for (const auto& row : p.contact) contact.push_back(flags_json(row));
  root["contact"] = std::move(contact);
  root["x0"] = vec_json(p.x0);
  root["foot_planted"] = flags_json(p.foot_planted);
  root["p_foot0_W"] = vec3_list_json(p.p_foot0_W);
  Json x_ref = Json::array();
  for (const auto& x : p.x_ref) x_ref.push_back(vec_json(x));
  root["x_ref"] = std::move(x_ref);
  root["p_foot_ref_W"] = vec3_table_json(p.p_foot_ref_W);
  root["f_ref_W"] = vec3_table_json(p.f_ref_W);
  Json& w = root["weights"] = Json::object();
  w["Q"] = vec_json(p.weights.Q);
  w["R_foot"] = vec_json(p.weights.R_foot);
  w["R_force"] = vec_json(p.weights.R_force);
  const RpcPhysics& ph = p.physics;
  Json& y = root["physics"] = Json::object();
  y["mass"] = ph.mass;
  Json inertia = Json::array();
  for (int r = 0; r < 3; ++r) inertia.push_back(vec_json(Eigen::Vector3d(ph.inertia_B.row(r).transpose())));
  y["inertia_B"] = std::move(inertia);
  y["hip_B"] = vec3_list_json(ph.hip_B);
  y["gravity"] = ph.gravity;
  y["mu"] = ph.mu;
  y["f_z_min"] = ph.f_z_min;
  y["f_z_max"] = ph.f_z_max;
  y["tan_beta"] = ph.tan_beta;
  y["p_z_min"] = ph.p_z_min;
  y["p_z_max"] = ph.p_z_max;
  y["ground_z"] = ph.ground_z;
  Json& lim = root["limits"] = Json::object();
  lim["roll_pitch_max"] = inst.limits.roll_pitch_max;
  lim["vel_max"] = inst.limits.vel_max;
  lim["omega_max"] = inst.limits.omega_max;
  lim["r_max"] = inst.limits.r_max;
  return dump(root);
}

bool instance_from_json(const std::string& text, RpcInstance* out, std::string* error) {
  Json root;
  if (!parse(text, &root, error)) return false;
  Reader rd{error};
  if (!root.is_object()) return rd.fail("", "the instance must be a JSON object");
  RpcInstance inst;
  RpcProblem& p = inst.problem;
  if (const auto n = root.find("name"); n != root.end()) {
    if (!n->is_string()) return rd.fail("name", "must be a string");
    inst.name = n->get<std::string>();
  }
  if (!rd.integer(rd.get(root, "num_legs", ""), "num_legs", &p.num_legs)) return false;
  if (p.num_legs < 1 || p.num_legs > 8) return rd.fail("num_legs", "must be in [1, 8]");
  const int L = p.num_legs;
  const Json* dt = rd.get(root, "dt", "");
  if (!rd.array(dt, "dt", -1)) return false;
  const int N = static_cast<int>(dt->size());
  if (N < 1) return rd.fail("dt", "must not be empty");
  p.dt.resize(N);
  for (int k = 0; k < N; ++k)
    if (!rd.num(&(*dt)[k], "dt[" + std::to_string(k) + "]", &p.dt[k])) return false;
  const Json* contact = rd.get(root, "contact", "");
  if (!rd.array(contact, "contact", N)) return false;
  p.contact.resize(N);
  for (int k = 0; k < N; ++k)
    if (!rd.flags(&(*contact)[k], "contact[" + std::to_string(k) + "]", L, &p.contact[k])) return false;
  if (!rd.vec<12>(rd.get(root, "x0", ""), "x0", &p.x0)) return false;
  if (!rd.flags(rd.get(root, "foot_planted", ""), "foot_planted", L, &p.foot_planted)) return false;
  if (!rd.vec3_list(rd.get(root, "p_foot0_W", ""), "p_foot0_W", L, &p.p_foot0_W)) return false;
  const Json* xr = rd.get(root, "x_ref", "");
  if (!rd.array(xr, "x_ref", N)) return false;
  p.x_ref.resize(N);
  for (int k = 0; k < N; ++k)
    if (!rd.vec<12>(&(*xr)[k], "x_ref[" + std::to_string(k) + "]", &p.x_ref[k])) return false;
  if (!rd.vec3_table(rd.get(root, "p_foot_ref_W", ""), "p_foot_ref_W", N, L, &p.p_foot_ref_W)) return false;
  if (!rd.vec3_table(rd.get(root, "f_ref_W", ""), "f_ref_W", N, L, &p.f_ref_W)) return false;
  const Json* w = rd.get(root, "weights", "");
  if (!rd.object(w, "weights")) return false;
  if (!rd.vec<12>(rd.get(*w, "Q", "weights."), "weights.Q", &p.weights.Q)) return false;
  if (!rd.vec<3>(rd.get(*w, "R_foot", "weights."), "weights.R_foot", &p.weights.R_foot)) return false;
  if (!rd.vec<3>(rd.get(*w, "R_force", "weights."), "weights.R_force", &p.weights.R_force)) return false;
  const Json* ph = rd.get(root, "physics", "");
  if (!rd.object(ph, "physics")) return false;
  RpcPhysics& y = p.physics;
  auto pnum = [&](const char* key, double* v) {
    return rd.num(rd.get(*ph, key, "physics."), std::string("physics.") + key, v);
  };
  if (!pnum("mass", &y.mass)) return false;
  const Json* I = rd.get(*ph, "inertia_B", "physics.");
  if (!rd.array(I, "physics.inertia_B", 3)) return false;
  for (int r = 0; r < 3; ++r) {
    Eigen::Vector3d row;
    if (!rd.vec<3>(&(*I)[r], "physics.inertia_B[" + std::to_string(r) + "]", &row)) return false;
    y.inertia_B.row(r) = row.transpose();
  }
  if (!rd.vec3_list(rd.get(*ph, "hip_B", "physics."), "physics.hip_B", L, &y.hip_B)) return false;
  if (!pnum("gravity", &y.gravity) || !pnum("mu", &y.mu) || !pnum("f_z_min", &y.f_z_min) ||
      !pnum("f_z_max", &y.f_z_max) || !pnum("tan_beta", &y.tan_beta) || !pnum("p_z_min", &y.p_z_min) ||
      !pnum("p_z_max", &y.p_z_max) || !pnum("ground_z", &y.ground_z))
    return false;
  if (const auto lim = root.find("limits"); lim != root.end()) {
    if (!rd.object(&*lim, "limits")) return false;
    auto lnum = [&](const char* key, double* v) {
      const auto e = lim->find(key);
      return e == lim->end() || rd.num(&*e, std::string("limits.") + key, v);
    };
    if (!lnum("roll_pitch_max", &inst.limits.roll_pitch_max) || !lnum("vel_max", &inst.limits.vel_max) ||
        !lnum("omega_max", &inst.limits.omega_max) || !lnum("r_max", &inst.limits.r_max))
      return false;
  }
  // The semantic checks (dt > 0, mass > 0, ...) are RpcNlp::configure's; run them here too so a bad file is
  // refused when it is read.
  RpcNlp check(L, N);
  if (!check.configure(p, error)) return false;
  *out = std::move(inst);
  return true;
}

std::string solution_to_json(const RpcSolution& s) {
  Json root = Json::object();
  // status: the SolveStatus value (0 = success, as before when it was IPOPT's code); its name and IPOPT's
  // code beside it.
  root["status"] = static_cast<int>(s.status);
  root["status_name"] = solve_status_name(s.status);
  root["ipopt_status"] = s.ipopt_status;
  root["iterations"] = s.iterations;
  root["cost"] = s.cost;
  root["solve_time_ms"] = s.solve_time_s * 1e3;  // the file keeps milliseconds
  Json x = Json::array();
  for (const auto& xk : s.x) x.push_back(vec_json(xk));
  root["x"] = std::move(x);
  root["r_W"] = vec3_table_json(s.r_W);
  root["f_W"] = vec3_table_json(s.f_W);
  return dump(root);
}

bool solution_from_json(const std::string& text, int num_legs, RpcSolution* out, std::string* error) {
  Json root;
  if (!parse(text, &root, error)) return false;
  Reader rd{error};
  if (!root.is_object()) return rd.fail("", "the solution must be a JSON object");
  RpcSolution s;
  int status = 0;
  if (!rd.integer(rd.get(root, "status", ""), "status", &status)) return false;
  if (status < 0 || status >= kNumSolveStatus) return rd.fail("status", "a solve status 0.." + std::to_string(kNumSolveStatus - 1));
  s.status = static_cast<SolveStatus>(status);
  if (const auto v = root.find("ipopt_status"); v != root.end())
    if (!rd.integer(&*v, "ipopt_status", &s.ipopt_status)) return false;
  if (!rd.integer(rd.get(root, "iterations", ""), "iterations", &s.iterations)) return false;
  if (!rd.num(rd.get(root, "cost", ""), "cost", &s.cost)) return false;
  if (const auto t = root.find("solve_time_ms"); t != root.end()) {  // the file keeps milliseconds
    if (!rd.num(&*t, "solve_time_ms", &s.solve_time_s)) return false;
    s.solve_time_s *= 1e-3;
  }
  const Json* x = rd.get(root, "x", "");
  if (!rd.array(x, "x", -1)) return false;
  const int N = static_cast<int>(x->size()) - 1;
  if (N < 1) return rd.fail("x", "needs at least 2 knots");
  s.x.resize(N + 1);
  for (int k = 0; k <= N; ++k)
    if (!rd.vec<12>(&(*x)[k], "x[" + std::to_string(k) + "]", &s.x[k])) return false;
  if (!rd.vec3_table(rd.get(root, "r_W", ""), "r_W", N, num_legs, &s.r_W)) return false;
  if (!rd.vec3_table(rd.get(root, "f_W", ""), "f_W", N, num_legs, &s.f_W)) return false;
  *out = std::move(s);
  return true;
}

bool read_text_file(const std::string& path, std::string* text, std::string* error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    *error = "cannot open '" + path + "'";
    return false;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  *text = ss.str();
  return true;
}

bool write_text_file(const std::string& path, const std::string& text, std::string* error) {
  std::ofstream f(path, std::ios::binary);
  if (!f || !(f << text)) {
    *error = "cannot write '" + path + "'";
    return false;
  }
  return true;
}

}  // namespace cheetah::rpc
