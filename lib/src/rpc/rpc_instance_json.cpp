#include "rpc/rpc_instance_json.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "rpc/mini_json.h"

namespace cheetah::rpc {
namespace {

using json::Value;
using json::Writer;

template <class V>
void write_vec(Writer* w, const V& v) {
  w->begin_array();
  for (int j = 0; j < static_cast<int>(v.size()); ++j) w->number(v[j]);
  w->end_array();
}
void write_vec3_list(Writer* w, const std::vector<Eigen::Vector3d>& v) {
  w->begin_array();
  for (const auto& e : v) write_vec(w, e);
  w->end_array();
}
void write_vec3_table(Writer* w, const std::vector<std::vector<Eigen::Vector3d>>& v) {
  w->begin_array();
  for (const auto& row : v) write_vec3_list(w, row);
  w->end_array();
}

// Reading with the key path in every message.
struct Reader {
  std::string* error;
  bool fail(const std::string& path, const std::string& what) {
    *error = "key '" + path + "': " + what;
    return false;
  }
  const Value* get(const Value& obj, const std::string& key, const std::string& path) {
    const Value* v = obj.find(key);
    if (!v) fail(path + key, "missing");
    return v;
  }
  bool num(const Value* v, const std::string& path, double* out) {
    if (!v) return false;
    if (v->type != Value::Type::Number || !std::isfinite(v->number)) return fail(path, "must be a finite number");
    *out = v->number;
    return true;
  }
  bool integer(const Value* v, const std::string& path, int* out) {
    double d = 0.0;
    if (!num(v, path, &d)) return false;
    if (d != std::floor(d) || std::fabs(d) > 1e9) return fail(path, "must be an integer");
    *out = static_cast<int>(d);
    return true;
  }
  bool array(const Value* v, const std::string& path, int size) {
    if (!v) return false;
    if (v->type != Value::Type::Array) return fail(path, "must be an array");
    if (size >= 0 && static_cast<int>(v->array.size()) != size)
      return fail(path, "must have " + std::to_string(size) + " entries, has " + std::to_string(v->array.size()));
    return true;
  }
  template <int D>
  bool vec(const Value* v, const std::string& path, Eigen::Matrix<double, D, 1>* out) {
    if (!array(v, path, D)) return false;
    for (int j = 0; j < D; ++j)
      if (!num(&v->array[j], path + "[" + std::to_string(j) + "]", &(*out)[j])) return false;
    return true;
  }
  bool vec3_list(const Value* v, const std::string& path, int size, std::vector<Eigen::Vector3d>* out) {
    if (!array(v, path, size)) return false;
    out->resize(v->array.size());
    for (size_t i = 0; i < v->array.size(); ++i)
      if (!vec<3>(&v->array[i], path + "[" + std::to_string(i) + "]", &(*out)[i])) return false;
    return true;
  }
  bool vec3_table(const Value* v, const std::string& path, int rows, int cols,
                  std::vector<std::vector<Eigen::Vector3d>>* out) {
    if (!array(v, path, rows)) return false;
    out->resize(v->array.size());
    for (size_t k = 0; k < v->array.size(); ++k)
      if (!vec3_list(&v->array[k], path + "[" + std::to_string(k) + "]", cols, &(*out)[k])) return false;
    return true;
  }
  bool flags(const Value* v, const std::string& path, int size, std::vector<uint8_t>* out) {
    if (!array(v, path, size)) return false;
    out->resize(v->array.size());
    for (size_t i = 0; i < v->array.size(); ++i) {
      int b = 0;
      if (!integer(&v->array[i], path + "[" + std::to_string(i) + "]", &b)) return false;
      if (b != 0 && b != 1) return fail(path + "[" + std::to_string(i) + "]", "must be 0 or 1");
      (*out)[i] = static_cast<uint8_t>(b);
    }
    return true;
  }
};

}  // namespace

std::string instance_to_json(const RpcInstance& inst) {
  const RpcProblem& p = inst.problem;
  Writer w;
  w.begin_object();
  w.key("format");
  w.string("cheetah-rpc-instance-1");
  w.key("name");
  w.string(inst.name);
  w.key("num_legs");
  w.integer(p.num_legs);
  w.key("dt");
  write_vec(&w, p.dt);
  w.key("contact");
  w.begin_array();
  for (const auto& row : p.contact) {
    w.begin_array();
    for (uint8_t c : row) w.integer(c);
    w.end_array();
  }
  w.end_array();
  w.key("x0");
  write_vec(&w, p.x0);
  w.key("foot_planted");
  w.begin_array();
  for (uint8_t c : p.foot_planted) w.integer(c);
  w.end_array();
  w.key("p_foot0_W");
  write_vec3_list(&w, p.p_foot0_W);
  w.key("x_ref");
  w.begin_array();
  for (const auto& x : p.x_ref) write_vec(&w, x);
  w.end_array();
  w.key("p_foot_ref_W");
  write_vec3_table(&w, p.p_foot_ref_W);
  w.key("f_ref_W");
  write_vec3_table(&w, p.f_ref_W);
  w.key("weights");
  w.begin_object();
  w.key("Q");
  write_vec(&w, p.weights.Q);
  w.key("R_foot");
  write_vec(&w, p.weights.R_foot);
  w.key("R_force");
  write_vec(&w, p.weights.R_force);
  w.end_object();
  const RpcPhysics& ph = p.physics;
  w.key("physics");
  w.begin_object();
  w.key("mass"); w.number(ph.mass);
  w.key("inertia_B");
  w.begin_array();
  for (int r = 0; r < 3; ++r) write_vec(&w, Eigen::Vector3d(ph.inertia_B.row(r).transpose()));
  w.end_array();
  w.key("hip_B"); write_vec3_list(&w, ph.hip_B);
  w.key("gravity"); w.number(ph.gravity);
  w.key("mu"); w.number(ph.mu);
  w.key("f_z_min"); w.number(ph.f_z_min);
  w.key("f_z_max"); w.number(ph.f_z_max);
  w.key("tan_beta"); w.number(ph.tan_beta);
  w.key("p_z_min"); w.number(ph.p_z_min);
  w.key("p_z_max"); w.number(ph.p_z_max);
  w.key("ground_z"); w.number(ph.ground_z);
  w.end_object();
  w.key("limits");
  w.begin_object();
  w.key("roll_pitch_max"); w.number(inst.limits.roll_pitch_max);
  w.key("vel_max"); w.number(inst.limits.vel_max);
  w.key("omega_max"); w.number(inst.limits.omega_max);
  w.key("r_max"); w.number(inst.limits.r_max);
  w.end_object();
  w.end_object();
  return w.str() + "\n";
}

bool instance_from_json(const std::string& text, RpcInstance* out, std::string* error) {
  std::string err;
  Value root;
  if (!json::parse(text, &root, &err)) {
    *error = err;
    return false;
  }
  Reader rd{error};
  if (root.type != Value::Type::Object) return rd.fail("", "the instance must be a JSON object");
  RpcInstance inst;
  RpcProblem& p = inst.problem;
  if (const Value* n = root.find("name")) {
    if (n->type != Value::Type::String) return rd.fail("name", "must be a string");
    inst.name = n->string;
  }
  if (!rd.integer(rd.get(root, "num_legs", ""), "num_legs", &p.num_legs)) return false;
  if (p.num_legs < 1 || p.num_legs > 8) return rd.fail("num_legs", "must be in [1, 8]");
  const int L = p.num_legs;
  const Value* dt = rd.get(root, "dt", "");
  if (!rd.array(dt, "dt", -1)) return false;
  const int N = static_cast<int>(dt->array.size());
  if (N < 1) return rd.fail("dt", "must not be empty");
  p.dt.resize(N);
  for (int k = 0; k < N; ++k)
    if (!rd.num(&dt->array[k], "dt[" + std::to_string(k) + "]", &p.dt[k])) return false;
  const Value* contact = rd.get(root, "contact", "");
  if (!rd.array(contact, "contact", N)) return false;
  p.contact.resize(N);
  for (int k = 0; k < N; ++k)
    if (!rd.flags(&contact->array[k], "contact[" + std::to_string(k) + "]", L, &p.contact[k])) return false;
  if (!rd.vec<12>(rd.get(root, "x0", ""), "x0", &p.x0)) return false;
  if (!rd.flags(rd.get(root, "foot_planted", ""), "foot_planted", L, &p.foot_planted)) return false;
  if (!rd.vec3_list(rd.get(root, "p_foot0_W", ""), "p_foot0_W", L, &p.p_foot0_W)) return false;
  const Value* xr = rd.get(root, "x_ref", "");
  if (!rd.array(xr, "x_ref", N)) return false;
  p.x_ref.resize(N);
  for (int k = 0; k < N; ++k)
    if (!rd.vec<12>(&xr->array[k], "x_ref[" + std::to_string(k) + "]", &p.x_ref[k])) return false;
  if (!rd.vec3_table(rd.get(root, "p_foot_ref_W", ""), "p_foot_ref_W", N, L, &p.p_foot_ref_W)) return false;
  if (!rd.vec3_table(rd.get(root, "f_ref_W", ""), "f_ref_W", N, L, &p.f_ref_W)) return false;
  const Value* w = rd.get(root, "weights", "");
  if (!w) return false;
  if (!rd.vec<12>(rd.get(*w, "Q", "weights."), "weights.Q", &p.weights.Q)) return false;
  if (!rd.vec<3>(rd.get(*w, "R_foot", "weights."), "weights.R_foot", &p.weights.R_foot)) return false;
  if (!rd.vec<3>(rd.get(*w, "R_force", "weights."), "weights.R_force", &p.weights.R_force)) return false;
  const Value* ph = rd.get(root, "physics", "");
  if (!ph) return false;
  RpcPhysics& y = p.physics;
  auto pnum = [&](const char* key, double* v) {
    return rd.num(rd.get(*ph, key, "physics."), std::string("physics.") + key, v);
  };
  if (!pnum("mass", &y.mass)) return false;
  const Value* I = rd.get(*ph, "inertia_B", "physics.");
  if (!rd.array(I, "physics.inertia_B", 3)) return false;
  for (int r = 0; r < 3; ++r) {
    Eigen::Vector3d row;
    if (!rd.vec<3>(&I->array[r], "physics.inertia_B[" + std::to_string(r) + "]", &row)) return false;
    y.inertia_B.row(r) = row.transpose();
  }
  if (!rd.vec3_list(rd.get(*ph, "hip_B", "physics."), "physics.hip_B", L, &y.hip_B)) return false;
  if (!pnum("gravity", &y.gravity) || !pnum("mu", &y.mu) || !pnum("f_z_min", &y.f_z_min) ||
      !pnum("f_z_max", &y.f_z_max) || !pnum("tan_beta", &y.tan_beta) || !pnum("p_z_min", &y.p_z_min) ||
      !pnum("p_z_max", &y.p_z_max) || !pnum("ground_z", &y.ground_z))
    return false;
  if (const Value* lim = root.find("limits")) {
    auto lnum = [&](const char* key, double* v) {
      const Value* e = lim->find(key);
      return e == nullptr || rd.num(e, std::string("limits.") + key, v);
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
  Writer w;
  w.begin_object();
  // status: the SolveStatus value (0 = success, as before when it was IPOPT's code); its name and IPOPT's
  // code beside it.
  w.key("status"); w.integer(static_cast<int>(s.status));
  w.key("status_name"); w.string(solve_status_name(s.status));
  w.key("ipopt_status"); w.integer(s.ipopt_status);
  w.key("iterations"); w.integer(s.iterations);
  w.key("cost"); w.number(s.cost);
  w.key("solve_time_ms"); w.number(s.solve_time_ms);
  w.key("x");
  w.begin_array();
  for (const auto& x : s.x) write_vec(&w, x);
  w.end_array();
  w.key("r_W"); write_vec3_table(&w, s.r_W);
  w.key("f_W"); write_vec3_table(&w, s.f_W);
  w.end_object();
  return w.str() + "\n";
}

bool solution_from_json(const std::string& text, int num_legs, RpcSolution* out, std::string* error) {
  std::string err;
  Value root;
  if (!json::parse(text, &root, &err)) {
    *error = err;
    return false;
  }
  Reader rd{error};
  RpcSolution s;
  int status = 0;
  if (!rd.integer(rd.get(root, "status", ""), "status", &status)) return false;
  if (status < 0 || status >= kNumSolveStatus) return rd.fail("status", "a solve status 0.." + std::to_string(kNumSolveStatus - 1));
  s.status = static_cast<SolveStatus>(status);
  if (const Value* v = root.find("ipopt_status"))
    if (!rd.integer(v, "ipopt_status", &s.ipopt_status)) return false;
  if (!rd.integer(rd.get(root, "iterations", ""), "iterations", &s.iterations)) return false;
  if (!rd.num(rd.get(root, "cost", ""), "cost", &s.cost)) return false;
  if (const Value* t = root.find("solve_time_ms"))
    if (!rd.num(t, "solve_time_ms", &s.solve_time_ms)) return false;
  const Value* x = rd.get(root, "x", "");
  if (!rd.array(x, "x", -1)) return false;
  const int N = static_cast<int>(x->array.size()) - 1;
  if (N < 1) return rd.fail("x", "needs at least 2 knots");
  s.x.resize(N + 1);
  for (int k = 0; k <= N; ++k)
    if (!rd.vec<12>(&x->array[k], "x[" + std::to_string(k) + "]", &s.x[k])) return false;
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
