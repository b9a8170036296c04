// Scenario loading: the predictor section, its options and its prior (ScenarioLoader, scenario_loader.hpp).
#include "scenario_loader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "kbc/predictors/oracle.hpp"
#include "kbc/sim/nominal_prior.hpp"
#include "registry_internal.hpp"
#include "trajectory_segments.hpp"

namespace kbc::sim::detail {

void ScenarioLoader::predictor(const YAML::Node& node) {
  if (auto t = node.IsMap() ? Reader::get(node, "type") : std::nullopt; t && t->IsScalar())
    if (auto factory = find_predictor(t->Scalar())) return registered_predictor(node, t->Scalar(), *factory);
  const bool keys_ok = in_.check_map(
      node, "predictor", {"type"},
      {"horizon",          "output_order",   "input_order", "delay",           "forgetting",   "initial_covariance",
       "covariance_limit", "iteration",      "warmup",      "trust_ratio",     "trust_window", "outlier_gate",
       "outlier_limit",    "stale_gate",     "coupling",    "offset",          "model",        "trust",
       "trust_samples",    "trust_variance", "prior",       "prior_covariance"});
  auto type = type_of(node, "predictor", predictor_types());  // a mistyped host type gets its did-you-mean too
  if (!type || !keys_ok) return;
  PredictorSpec& p = out_.predictor;
  p.type = *type;
  auto int_in = [&](const char* key, int low, int high, int& target) {
    auto v = Reader::get(node, key);
    if (!v) return;
    auto i = in_.integer(*v, std::string("predictor.") + key);
    if (!i) return;
    if (*i < low || *i > high)
      in_.error(*v, std::string("predictor.") + key + " must be between " + std::to_string(low) + " and " +
                        std::to_string(high));
    else target = static_cast<int>(*i);
  };
  int_in("horizon", 1, 8, p.horizon);
  SelfTuningOptions& st = p.self_tuning;
  int_in("output_order", 1, 6, st.output_order);
  int_in("input_order", 1, 6, st.input_order);
  int_in("delay", 1, 4, st.delay);
  int_in("warmup", 1, 1000000, st.warmup);
  st.horizon = p.horizon;
  if (st.output_order + st.input_order > max_rls_parameters)
    in_.error(node, "predictor: output_order + input_order must be at most " + std::to_string(max_rls_parameters));
  if (st.delay > p.horizon)
    in_.error(node, "predictor: delay " + std::to_string(st.delay) + " exceeds horizon " + std::to_string(p.horizon) +
                        "; the reference chosen now would not reach the predicted output");
  auto positive = [&](const char* key, double& target, double high) {
    auto v = Reader::get(node, key);
    if (!v) return;
    auto x = in_.number(*v, std::string("predictor.") + key);
    if (x && (!(*x > 0) || *x > high)) in_.error(*v, std::string("predictor.") + key + " is out of range");
    else if (x) target = *x;
  };
  positive("forgetting", st.rls.forgetting, 1.0);
  positive("initial_covariance", st.rls.initial_covariance, max_initial_covariance);
  positive("covariance_limit", st.rls.covariance_limit, max_covariance_limit);
  positive("trust_ratio", st.trust_ratio, 1e6);
  positive("trust_window", st.trust_window, 1.0);
  positive("trust_variance", st.trust_variance, 1e12);
  positive("prior_covariance", st.prior_covariance, max_initial_covariance);
  if (st.trust_window >= 1.0)
    in_.error(*Reader::get(node, "trust_window"),
              "predictor.trust_window must be below 1 (a window of weight 1 never forgets)");
  if (auto v = Reader::get(node, "outlier_gate")) {  // 0: off
    auto x = in_.number(*v, "predictor.outlier_gate");
    if (x && (!(*x >= 0) || *x > 1e6)) in_.error(*v, "predictor.outlier_gate must be 0 (off) or up to 1e6 RMS errors");
    else if (x) st.outlier_gate = *x;
  }
  int_in("outlier_limit", 0, 1000000, st.outlier_limit);
  int_in("trust_samples", 0, max_trust_samples, st.trust_samples);
  if (auto t = Reader::get(node, "trust")) {
    auto s = in_.text(*t, "predictor.trust");
    if (s && *s == "window") st.trust = TrustRule::window;
    else if (s && *s == "naive") st.trust = TrustRule::naive;
    else if (s)
      in_.error(
          *t, "predictor.trust must be 'window' (the model now against the servo) or 'naive' (against X(k+1) = X(k))");
  }
  if (auto g = Reader::get(node, "stale_gate")) st.stale_gate = in_.boolean(*g, "predictor.stale_gate").value_or(true);
  if (auto c = Reader::get(node, "coupling")) coupling(*c, st);
  if (auto o = Reader::get(node, "offset")) st.offset = in_.boolean(*o, "predictor.offset").value_or(false);
  if (self_tuning_parameters(axes(), st) > max_rls_parameters)
    in_.error(node,
              "predictor: output_order + input_order (x axes with coupling, + x other axes with coupling: "
              "outputs) + offset must be at most " +
                  std::to_string(max_rls_parameters) +
                  " parameters; these "
                  "need " +
                  std::to_string(self_tuning_parameters(axes(), st)));
  if (auto it = Reader::get(node, "iteration")) {
    auto s = in_.text(*it, "predictor.iteration");
    if (s && *s == "affine") st.iteration = IterationRule::affine;
    else if (s && *s == "eq6") st.iteration = IterationRule::eq6;
    else if (s) in_.error(*it, "predictor.iteration must be 'affine' (exact increment) or 'eq6' (the paper's eq. (6))");
  }
  if (auto m = Reader::get(node, "model")) {
    auto s = in_.text(*m, "predictor.model");
    if (s && *s == "positional") st.model = ModelForm::positional;
    else if (s && *s == "incremental") st.model = ModelForm::incremental;
    else if (s)
      in_.error(*m, "predictor.model must be 'positional' (ARX in X, Xr) or 'incremental' (ARX in their increments)");
  }
  if (auto v = Reader::get(node, "prior")) prior(*v, st);  // after the orders: they fix its size
}

// predictor.coupling: false; true or references (the other axes' references); outputs (their measured
// output increments, their targets over the horizon).
void ScenarioLoader::coupling(const YAML::Node& node, SelfTuningOptions& st) {
  if (node.IsScalar() && node.Scalar() == "references") st.coupling = true;
  else if (node.IsScalar() && node.Scalar() == "outputs") st.output_coupling = true;
  else if (node.IsScalar() && (node.Scalar() == "true" || node.Scalar() == "false"))
    st.coupling = in_.boolean(node, "predictor.coupling").value_or(false);  // a tagged one is refused there
  else
    in_.error(node,
              "predictor.coupling must be false, true or references (the other axes' references), or outputs "
              "(their measured output increments), got " +
                  yaml::describe(node) +
                  (node.IsScalar() ? yaml::did_you_mean(node.Scalar(), {"references", "outputs"}) : ""));
}

void ScenarioLoader::prior(const YAML::Node& node, SelfTuningOptions& st) {
  if (!out_.subsystem) return;  // the plant's problems are reported
  const int n = self_tuning_parameters(axes(), st);
  const std::string layout = "output_order " + std::to_string(st.output_order) + " + input_order " +
                             std::to_string(st.input_order) + (st.coupling ? " x " + std::to_string(axes()) : "") +
                             (st.output_coupling ? " + input_order x " + std::to_string(axes() - 1) + " outputs" : "") +
                             (st.offset ? " + offset" : "");
  std::optional<NominalPrior> nominal;  // computed once, for every `nominal` of the node
  auto one = [&](const YAML::Node& value, const std::string& what, int axis) -> std::optional<std::vector<double>> {
    if (value.IsScalar() && value.Scalar() == "nominal") {
      if (!nominal) nominal = nominal_prior(*out_.subsystem, st);
      if (!nominal->known) {
        in_.error(value, what + ": nominal is not known for plant '" + plant_type_ + "' with servo '" + servo_type_ +
                             "': " + nominal->error);
        return std::nullopt;
      }
      if (nominal->theta.empty()) {
        in_.error(value, what + ": nominal: " + nominal->error);
        return std::nullopt;
      }
      return nominal->theta[static_cast<std::size_t>(std::max(axis, 0))];
    }
    if (value.IsScalar() && !yaml::parse_finite_number(value.Scalar())) {
      in_.error(value, what + " must be 'nominal' or a list of numbers, got " + yaml::describe(value) +
                           yaml::did_you_mean(value.Scalar(), {"nominal"}));
      return std::nullopt;
    }
    auto theta = in_.numbers(value, what);
    if (!theta) return std::nullopt;
    if (theta->size() != static_cast<std::size_t>(n)) {
      in_.error(value, what + " has " + std::to_string(theta->size()) + " numbers; the model has " + std::to_string(n) +
                           " parameters (" + layout + ")");
      return std::nullopt;
    }
    return theta;
  };
  std::vector<std::vector<double>> models;
  bool ok = true;
  // A list holding lists or `nominal` is one model per axis; any other list is one model.
  const bool list_of_numbers = node.IsSequence() && std::none_of(node.begin(), node.end(), [](const YAML::Node& x) {
                                 return x.IsSequence() || (x.IsScalar() && x.Scalar() == "nominal");
                               });
  if (node.IsScalar() || list_of_numbers) {  // one model for every axis
    auto theta = one(node, "predictor.prior", -1);
    if (!theta) return;
    if (node.IsScalar()) models = nominal->theta;  // each axis its own nominal loop
    else models.push_back(*theta);
  } else if (node.IsSequence()) {  // one per axis
    if (node.size() != static_cast<std::size_t>(axes())) {
      in_.error(node, "predictor.prior gives " + std::to_string(node.size()) + " models; the plant has " +
                          std::to_string(axes()) + " axes (give one list per axis, or one list for all)");
      return;
    }
    for (std::size_t a = 0; a < node.size(); ++a) {
      auto theta = one(node[a], "predictor.prior of axis " + out_.subsystem->axis_name(static_cast<int>(a)),
                       static_cast<int>(a));
      ok = ok && theta;
      if (theta) models.push_back(*theta);
    }
  } else if (node.IsMap()) {  // by axis name; an axis not named starts without a prior
    std::vector<std::string> names;
    for (int a = 0; a < axes(); ++a) names.push_back(out_.subsystem->axis_name(a));
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string();
      if (std::find(names.begin(), names.end(), key) != names.end()) continue;
      in_.error(it->first, "predictor.prior: unknown axis '" + key + "'" + yaml::did_you_mean(key, names));
      ok = false;
    }
    models.assign(static_cast<std::size_t>(axes()), {});
    for (int a = 0; a < axes(); ++a)
      if (auto v = Reader::get(node, names[static_cast<std::size_t>(a)])) {
        auto theta = one(*v, "predictor.prior." + names[static_cast<std::size_t>(a)], a);
        ok = ok && theta;
        if (theta) models[static_cast<std::size_t>(a)] = *theta;
      }
  } else {
    in_.error(node, "predictor.prior must be 'nominal' or a list of numbers, got " + yaml::describe(node));
    return;
  }
  if (ok) st.prior = std::move(models);
}

void ScenarioLoader::registered_predictor(const YAML::Node& node, const std::string& type,
                                          const PredictorFactory& factory) {
  if (!out_.subsystem) return;  // the plant's problems are reported
  std::shared_ptr<const Predictor> made;
  try {
    made = factory({view(in_, node), out_.subsystem});
  } catch (const std::exception& e) {
    in_.error(node, "predictor: " + std::string(e.what()));
    return;
  }
  if (!made) return;  // reported by the factory
  if (made->horizon() < 1 || made->horizon() > 8) {
    in_.error(node, "predictor: type '" + type + "' has horizon " + std::to_string(made->horizon()) +
                        "; it must be between 1 and 8");
    return;
  }
  out_.predictor.type = type;
  out_.predictor.horizon = made->horizon();
  out_.predictor.registered = std::move(made);
}
}  // namespace kbc::sim::detail
