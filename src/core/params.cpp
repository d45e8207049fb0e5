#include "sht_tracker/params.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace sht {
namespace {

// Accessor helpers: each table row reads and writes one field through a member pointer.
template <typename T>
ParamInfo row(const char* name, T Params::*field, double lo, double hi, const char* stage,
              bool reinit, const char* description) {
  ParamInfo info;
  info.name = name;
  if (std::is_same<T, bool>::value) {
    info.type = ParamType::kBool;
  } else if (std::is_same<T, int>::value) {
    info.type = ParamType::kInt;
  } else {
    info.type = ParamType::kDouble;
  }
  info.min_value = lo;
  info.max_value = hi;
  info.stage = stage;
  info.needs_reinit = reinit;
  info.description = description;
  info.read = [field](const Params& p) { return static_cast<double>(p.*field); };
  info.write = [field](Params& p, double v) {
    if (std::is_same<T, bool>::value) {
      p.*field = static_cast<T>(v != 0.0);
    } else if (std::is_same<T, int>::value) {
      // Keep NaN / out-of-int values detectable by validate(): clamp to the int range ends.
      if (!std::isfinite(v)) {
        p.*field = static_cast<T>(-2147483647);
      } else {
        p.*field = static_cast<T>(std::max(-2147483647.0, std::min(2147483647.0, std::round(v))));
      }
    } else {
      p.*field = static_cast<T>(v);
    }
  };
  return info;
}

std::vector<ParamInfo> buildTable() {
  using P = Params;
  return {
      row("num_particles", &P::num_particles, 10, 5000, "particle_filter", false,
          "particles drawn around the centre each frame"),
      row("template_size", &P::template_size, 8, 64, "particle_filter", true,
          "side of the canonical template grid (even)"),
      row("sigma_x", &P::sigma_x, 0.0, 100.0, "particle_filter", false,
          "random-walk std. dev. of the centre x, pixels"),
      row("sigma_y", &P::sigma_y, 0.0, 100.0, "particle_filter", false,
          "random-walk std. dev. of the centre y, pixels"),
      row("sigma_rotation", &P::sigma_rotation, 0.0, 1.0, "particle_filter", false,
          "random-walk std. dev. of the rotation, radians"),
      row("sigma_scale", &P::sigma_scale, 0.0, 0.5, "particle_filter", false,
          "random-walk std. dev. of log scale"),
      row("sigma_aspect", &P::sigma_aspect, 0.0, 0.5, "particle_filter", false,
          "random-walk std. dev. of log aspect ratio"),
      row("sigma_skew", &P::sigma_skew, 0.0, 0.5, "particle_filter", false,
          "random-walk std. dev. of the skew, radians"),
      row("seed", &P::seed, 0, 2147483647, "particle_filter", true,
          "seed of the particle generator"),
      row("motion_prior_weight", &P::motion_prior_weight, 0.0, 100.0, "particle_filter", false,
          "weight of the transition prior in the MAP ranking of the particles"),
      row("local_keep_last_share", &P::local_keep_last_share, 0.0, 1.0, "particle_filter", false,
          "share of the particles kept around the last estimate when searching at a candidate"),
      row("jump_penalty", &P::jump_penalty, 0.0, 100.0, "particle_filter", false,
          "cost per box width of a jump to a candidate beyond jump_free_distance (0 = off)"),
      row("jump_free_distance", &P::jump_free_distance, 0.0, 100.0, "particle_filter", false,
          "distance in box widths a candidate may move the estimate without the jump penalty"),
      row("jump_max_distance", &P::jump_max_distance, 0.0, 100.0, "particle_filter", false,
          "distance in box widths beyond which the jump penalty stops growing (0 = no cap)"),
      row("recovery_share", &P::recovery_share, 0.0, 1.0, "particle_filter", false,
          "share of the particles drawn around the last confident estimate after an unconfident frame"),
      row("recovery_frames", &P::recovery_frames, 0, 100000, "particle_filter", false,
          "frames after the last confident estimate during which recovery particles are drawn"),

      row("max_basis", &P::max_basis, 1, 64, "l2rls", true, "PCA basis vectors kept"),
      row("update_interval", &P::update_interval, 1, 100, "l2rls", false,
          "tracked patches per incremental PCA batch"),
      row("forgetting_factor", &P::forgetting_factor, 0.5, 1.0, "l2rls", false,
          "forgetting factor of the incremental PCA"),
      row("lambda", &P::lambda, 1e-9, 1.0, "l2rls", false,
          "ridge weight of the PCA coefficients in the L2-RLS coding"),
      row("square_lambda", &P::square_lambda, 1e-9, 1e3, "l2rls", false,
          "ridge weight of the square-template (occlusion) coefficients"),
      row("occlusion_threshold", &P::occlusion_threshold, 1e-4, 1.0, "l2rls", false,
          "|e| at or above this marks a pixel occluded (grey in [0,1])"),
      row("occlusion_penalty", &P::occlusion_penalty, 0.0, 100.0, "l2rls", false,
          "weight of the occlusion L1 norm in the likelihood"),
      row("likelihood_scale", &P::likelihood_scale, 1e-5, 10.0, "l2rls", false,
          "per-pixel error scale of the confidence exp(-err/scale)"),
      row("occlusion_ratio_add", &P::occlusion_ratio_add, 0.0, 1.0, "l2rls", false,
          "occlusion ratio below which a patch updates the PCA unchanged"),
      row("occlusion_ratio_skip", &P::occlusion_ratio_skip, 0.0, 1.0, "l2rls", false,
          "occlusion ratio above which a patch is left out of the PCA update"),
      row("update_min_confidence", &P::update_min_confidence, 0.0, 1.0, "l2rls", false,
          "confidence of the estimate below which no model is updated"),

      row("use_global_search", &P::use_global_search, 0, 1, "global_search", false,
          "saliency-guided global search (false = NSGS ablation)"),
      row("saliency_size", &P::saliency_size, 32, 512, "global_search", true,
          "side of the resized frame the feature maps are computed on"),
      row("saliency_lambda", &P::saliency_lambda, 1e-6, 1e6, "global_search", false,
          "ridge weight of the saliency weight regression"),
      row("distance_penalty", &P::distance_penalty, 0.0, 50.0, "global_search", false,
          "strength of the distance prior around the last centre"),
      row("binarize_threshold", &P::binarize_threshold, 0.0, 1.0, "global_search", false,
          "binarisation threshold relative to the map maximum"),
      row("min_region_area", &P::min_region_area, 1, 40000, "global_search", false,
          "minimum connected-region area on the saliency map, pixels"),
      row("max_candidates", &P::max_candidates, 1, 100, "global_search", false,
          "largest regions kept as candidates"),
      row("candidate_samples", &P::candidate_samples, 1, 200, "global_search", false,
          "patches scored per candidate: its centroid and positions drawn around it"),
      row("candidate_refine_top", &P::candidate_refine_top, 0, 100, "global_search", false,
          "only the best centroids get samples around them (0 = every candidate)"),
      row("dual_local_search", &P::dual_local_search, 0, 1, "global_search", false,
          "case 2 with a far candidate: local search around it and the last estimate"),
      row("dual_min_distance", &P::dual_min_distance, 0.0, 100.0, "global_search", false,
          "box widths between candidate and last estimate above which both are searched"),
      row("use_mirror", &P::use_mirror, 0, 1, "global_search", false,
          "also score the candidates mirrored left-right (a target that turned round)"),
      row("tau_low", &P::tau_low, 0.0, 1.0, "global_search", false,
          "confidence below which local search centres on the last estimate"),
      row("tau_high", &P::tau_high, 0.0, 1.0, "global_search", false,
          "confidence above which the candidate is accepted without local search"),
      row("tau_weight", &P::tau_weight, 0.0, 1.0, "global_search", false,
          "confidence above which the saliency weights are re-learnt"),

      row("use_superpixel_matching", &P::use_superpixel_matching, 0, 1, "superpixel", false,
          "superpixel HSV matching (false = NSM ablation)"),
      row("num_superpixel_candidates", &P::num_superpixel_candidates, 1, 1000, "superpixel",
          false, "best L2-RLS particles passed to superpixel matching (Ns)"),
      row("num_superpixels", &P::num_superpixels, 2, 400, "superpixel", false,
          "SLIC superpixels wanted per patch"),
      row("slic_iterations", &P::slic_iterations, 1, 50, "superpixel", false, "SLIC iterations"),
      row("superpixel_mode", &P::superpixel_mode, 0, 1, "superpixel", false,
          "0 = SLIC per patch, 1 = SLIC once on the union of the patches"),
      row("superpixel_patch_size", &P::superpixel_patch_size, 8, 256, "superpixel", false,
          "side of the warped colour patch SLIC runs on"),
      row("histogram_sharpness", &P::histogram_sharpness, 0.01, 1000.0, "superpixel", false,
          "k_o of the soft HSV histogram"),
      row("histogram_error_offset", &P::histogram_error_offset, 1e-3, 100.0, "superpixel", false,
          "k_h of the histogram error 1/(k_h + L_h)"),
      row("template_rate", &P::template_rate, 0.0, 1.0, "superpixel", false,
          "gamma of the HSV template update"),
      row("template_anchor", &P::template_anchor, 0.0, 1.0, "superpixel", false,
          "rho, share of the first-frame HSV histogram in each template update (0 = paper)"),
      row("appearance_weight", &P::appearance_weight, 0.0, 1.0, "superpixel", false,
          "mu1, weight of the L2-RLS error in the joint likelihood (mu2 = 1 - mu1)"),
      row("joint_motion_prior", &P::joint_motion_prior, 0, 1, "superpixel", false,
          "rank the Ns candidates by joint likelihood times transition prior"),

      row("use_refinement", &P::use_refinement, 0, 1, "refinement", false,
          "linear refinement search (false = NLRS ablation, MAP)"),
      row("num_refine", &P::num_refine, 1, 50, "refinement", false,
          "best particles combined by the refinement (Nl)"),
      row("refine_kappa", &P::refine_kappa, 0.0, 100.0, "refinement", false,
          "kappa, ridge weight of beta"),
      row("refine_ridge", &P::refine_ridge, 0.0, 1.0, "refinement", false,
          "ridge added to M^T M relative to its trace"),
      row("refine_max_iterations", &P::refine_max_iterations, 1, 1000, "refinement", false,
          "iteration cap of the alternating solver"),
      row("refine_tolerance", &P::refine_tolerance, 0.0, 1.0, "refinement", false,
          "convergence tolerance on alpha"),
      row("refine_mask_occlusion", &P::refine_mask_occlusion, 0, 1, "refinement", false,
          "leave the pixels the square templates mark occluded out of the refinement"),
      row("refine_guard", &P::refine_guard, 0, 1, "refinement", false,
          "keep the best particle when the L2-RLS cost of the refined state is worse"),

      row("use_scale_filter", &P::use_scale_filter, 0, 1, "refinement", false,
          "re-estimate the scale of the estimate with a correlation filter over scales (DSST)"),
      row("scale_filter_scales", &P::scale_filter_scales, 3, 129, "refinement", true,
          "scale samples of the scale filter (odd)"),
      row("scale_filter_step", &P::scale_filter_step, 1.001, 1.5, "refinement", true,
          "ratio between neighbouring scale samples"),
      row("scale_filter_cell", &P::scale_filter_cell, 2, 16, "refinement", true,
          "HOG cell of the scale filter, pixels of its 32x32 sample (2, 4, 8 or 16)"),
      row("scale_filter_rate", &P::scale_filter_rate, 0.0, 1.0, "refinement", false,
          "learning rate of the scale filter"),
      row("scale_filter_lambda", &P::scale_filter_lambda, 1e-9, 1e3, "refinement", false,
          "regularisation of the scale filter"),
      row("scale_filter_sigma_scale", &P::scale_filter_sigma_scale, 0.0, 0.5, "refinement",
          false, "std. dev. of log(s) of the particles while the scale filter is on"),
      row("use_aspect_filter", &P::use_aspect_filter, 0, 1, "refinement", false,
          "re-estimate the aspect ratio with the same filter over height/width at constant area"),

      row("use_translation_filter", &P::use_translation_filter, 0, 1, "refinement", false,
          "score the particles by a correlation filter of the target against its surroundings"),
      row("translation_filter_weight", &P::translation_filter_weight, 0.0, 100.0, "refinement",
          false, "weight of the relative response of the translation filter in the particle cost"),
      row("translation_filter_centre", &P::translation_filter_centre, 0, 1, "refinement", false,
          "centre the local search on the peak of the translation filter"),
      row("translation_filter_check_candidates", &P::translation_filter_check_candidates, 0, 1,
          "refinement", false,
          "a saliency candidate moves the search only if the translation filter prefers it"),
      row("translation_filter_min_psr", &P::translation_filter_min_psr, 0.0, 1000.0,
          "refinement", false, "PSR below which the translation filter does not steer the search"),
      row("translation_filter_update_psr", &P::translation_filter_update_psr, 0.0, 1000.0,
          "refinement", false, "PSR below which the translation filter does not learn the frame"),
      row("translation_filter_padding", &P::translation_filter_padding, 0.2, 4.0, "refinement",
          true, "translation filter window: the box times 1 + padding"),
      row("translation_filter_cell", &P::translation_filter_cell, 1, 8, "refinement", true,
          "cell side of the translation filter, pixels of its resampled window"),
      row("translation_filter_sigma", &P::translation_filter_sigma, 0.01, 1.0, "refinement", true,
          "std. dev. of the desired response of the translation filter, relative to the target side"),
      row("translation_filter_lambda", &P::translation_filter_lambda, 1e-9, 1e3, "refinement",
          false, "regularisation of the translation filter"),
      row("translation_filter_rate", &P::translation_filter_rate, 0.0, 1.0, "refinement", false,
          "learning rate of the translation filter"),

      row("translation_filter_support", &P::translation_filter_support, 0.0, 3.0, "refinement",
          false, "spatial support of the translation filter in target sizes (0 = the window)"),
      row("translation_filter_support_floor", &P::translation_filter_support_floor, 0.0, 1.0,
          "refinement", false, "share of the translation filter kept outside its support"),
      row("translation_filter_colour_weight", &P::translation_filter_colour_weight, 0.0, 1.0,
          "refinement", false, "share of the colour histogram model in the translation response"),
      row("translation_filter_colour_rate", &P::translation_filter_colour_rate, 0.0, 1.0,
          "refinement", false, "learning rate of the colour histograms of the translation filter"),

      row("low_confidence_threshold", &P::low_confidence_threshold, 0.0, 1.0, "status", false,
          "confidence below which the status is low confidence"),
      row("lost_threshold", &P::lost_threshold, 0.0, 1.0, "status", false,
          "confidence below which the status is lost"),
      row("status_low_psr", &P::status_low_psr, 0.0, 1000.0, "status", false,
          "translation filter PSR below which the status reported is low confidence"),
      row("status_lost_psr", &P::status_lost_psr, 0.0, 1000.0, "status", false,
          "translation filter PSR below which the status reported is lost"),
  };
}

std::string formatValue(double v, ParamType type) {
  std::ostringstream os;
  if (type == ParamType::kBool) {
    os << (v != 0.0 ? "true" : "false");
  } else if (type == ParamType::kInt) {
    os << static_cast<long long>(v);
  } else {
    os.precision(10);
    os << v;
  }
  return os.str();
}

}  // namespace

const std::vector<ParamInfo>& paramTable() {
  static const std::vector<ParamInfo> table = buildTable();
  return table;
}

std::vector<std::string> Params::validate() const {
  std::vector<std::string> errors;
  for (const ParamInfo& info : paramTable()) {
    const double v = info.read(*this);
    if (!std::isfinite(v) || v < info.min_value || v > info.max_value) {
      std::ostringstream os;
      os << info.name << " = " << formatValue(v, info.type) << " is outside the allowed range ["
         << formatValue(info.min_value, info.type) << ", " << formatValue(info.max_value, info.type)
         << "]";
      errors.push_back(os.str());
    }
  }
  if (template_size % 2 != 0) {
    errors.push_back("template_size = " + std::to_string(template_size) +
                     " must be even (the square templates are 2x2 blocks)");
  }
  if (scale_filter_cell != 2 && scale_filter_cell != 4 && scale_filter_cell != 8 &&
      scale_filter_cell != 16) {
    errors.push_back("scale_filter_cell = " + std::to_string(scale_filter_cell) +
                     " must be 2, 4, 8 or 16 (it must divide the 32x32 HOG window)");
  }
  if (scale_filter_scales % 2 == 0) {
    errors.push_back("scale_filter_scales = " + std::to_string(scale_filter_scales) +
                     " must be odd (one sample at the current scale)");
  }
  if (!(tau_low < tau_weight && tau_weight < tau_high)) {
    std::ostringstream os;
    os << "tau_low < tau_weight < tau_high is required, got " << tau_low << ", " << tau_weight
       << ", " << tau_high;
    errors.push_back(os.str());
  }
  if (!(lost_threshold <= low_confidence_threshold)) {
    std::ostringstream os;
    os << "lost_threshold = " << lost_threshold << " must not exceed low_confidence_threshold = "
       << low_confidence_threshold;
    errors.push_back(os.str());
  }
  if (!(occlusion_ratio_add <= occlusion_ratio_skip)) {
    std::ostringstream os;
    os << "occlusion_ratio_add = " << occlusion_ratio_add
       << " must not exceed occlusion_ratio_skip = " << occlusion_ratio_skip;
    errors.push_back(os.str());
  }
  return errors;
}

bool Params::set(const std::string& name, const std::string& value, std::string* error) {
  for (const ParamInfo& info : paramTable()) {
    if (info.name != name) continue;
    double v = 0.0;
    if (info.type == ParamType::kBool) {
      if (value == "true" || value == "1" || value == "True") {
        v = 1.0;
      } else if (value == "false" || value == "0" || value == "False") {
        v = 0.0;
      } else {
        if (error) *error = name + ": '" + value + "' is not a boolean (true/false)";
        return false;
      }
    } else {
      char* end = nullptr;
      v = std::strtod(value.c_str(), &end);
      if (value.empty() || end == nullptr || *end != '\0') {
        if (error) *error = name + ": '" + value + "' is not a number";
        return false;
      }
      if (info.type == ParamType::kInt && std::isfinite(v) && v != std::round(v)) {
        if (error) *error = name + ": '" + value + "' is not a whole number";
        return false;
      }
      // A whole number beyond the parameter's range (or non-finite) would be clamped by the
      // int conversion and then reported as a value the user never gave: refuse it here.
      if (info.type == ParamType::kInt && !(v >= info.min_value && v <= info.max_value)) {
        if (error) {
          *error = name + ": '" + value + "' is outside the allowed range [" +
                   formatValue(info.min_value, info.type) + ", " +
                   formatValue(info.max_value, info.type) + "]";
        }
        return false;
      }
    }
    info.write(*this, v);
    return true;
  }
  if (error) *error = "unknown parameter '" + name + "'";
  return false;
}

std::string Params::get(const std::string& name) const {
  for (const ParamInfo& info : paramTable()) {
    if (info.name == name) return formatValue(info.read(*this), info.type);
  }
  return std::string();
}

}  // namespace sht
