#pragma once
// Every parameter of the DEM twin (paper §2.4–2.6, Tables 4–7).
// SI units inside; names carry the unit. Each default says where it comes from.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rig/common/cone.hpp"

namespace rig::sim {

// Which normal law a contact family uses.
enum class NormalModel {
  eepa,          // Edinburgh Elasto-Plastic Adhesion (Thakur et al. 2014; contact/eepa_normal.hpp)
  hertz_mindlin  // Hertz normal + Mindlin no-slip tangential, no adhesion (cross-checks)
};

// How the viscous normal damping is derived from the restitution coefficient e.
enum class DampingMode {
  // Default. The damping is solved (once, numerically, on the scale-free contact ODE) so
  // that the complete adhesion-free normal law — plastic hysteresis included — gives e in a
  // free head-on collision. The contact then rebounds with the restitution of Tables 6/7.
  total,
  // The damping alone would give e on an elastic Hertz contact (EDEM-like); EEPA plasticity
  // then dissipates on top, so a free EEPA collision rebounds below e.
  viscous_only,
};

// How rolling resistance (paper §2.4, eq. 5) is integrated (rig/sim/contact/rolling_resistance.hpp).
enum class RollingModel {
  // Eq. 5 as a constant directional torque −μr |F_n| R ω̂ (EDEM's CDT, what the paper's
  // calibration used), capped so that it cannot reverse the relative rotation in one step.
  // Under a steady torque the cap lets a particle creep at ω = M dt / I, so the bed's
  // resistance depends on the time step and on the loading rate (sim/README.md "Rate
  // behaviour": a numerical artefact).
  constant_torque,
  // Default: elastic–plastic spring–dashpot (Ai et al. 2011, model C; LIGGGHTS `epsd2`): a
  // torque spring on the relative rolling rotation, k_r = k_t R*², capped at eq. 5's
  // μr |F_n| R. A particle at rest resists a steady torque below the cap: rate-independent.
  elastic_plastic,
};

// Elastic properties of one material (Table 6: Poisson's ratios; the shear modulus is not
// in the paper, see TwinParams::soil).
struct Material {
  double shear_modulus_pa = 3.0e6;
  double poisson = 0.32;
  double density_kg_m3 = 2700.0;  // soil: only the starting value, the bed tunes it (Table 9)
  double youngs_modulus_pa() const { return 2.0 * shear_modulus_pa * (1.0 + poisson); }
};

// One contact family (particle–particle, particle–container or particle–tool).
struct ContactParams {
  NormalModel model = NormalModel::eepa;
  double restitution = 0.45;               // Table 6 soil–soil
  double friction = 0.81;                  // μ, Table 6 soil–soil
  double rolling_friction = 0.29;          // μr, Table 6 soil–soil
  // EEPA (Table 5 fixed values; Δγ and f0 calibrated in the paper, §2.7 ranges).
  double surface_energy_j_m2 = 0.1;        // Δγ >= 0, J/m²; §2.7 range 0.1–1.0 J/m² (Table 12's "J·m⁻¹" 9–18 is not used)
  double pull_off_force_n = -0.01;         // f0 <= 0; §2.7 range −0.01 to −0.15 N
  double plasticity_ratio = 0.75;          // λp in [0, 1), Table 5
  double slope_exponent = 1.5;             // n > 0, Table 5
  double tensile_exponent = 5.0;           // X > 0, Table 5
  double tangential_stiffness_multiplier = 2.0 / 7.0;  // Table 5: 0.28571
  DampingMode damping = DampingMode::total;
  RollingModel rolling_model = RollingModel::elastic_plastic;
  // η_r of the rolling dashpot, a fraction of its critical damping 2√(I_r k_r), active
  // only below the cap (Ai et al. 2011 recommend 0.3).
  double rolling_damping_ratio = 0.3;
  // Viscous overstress on the EEPA spring (rig/sim/contact/viscous_overstress.hpp, sim/README.md
  // "Rate behaviour"): the excess pore pressure of compression faster than the relaxation time
  // τ, a Maxwell arm κ k1 beside the spring (loading far faster than τ meets (1 + κ) k1).
  // κ = 0 (default): the rate-independent EEPA of the paper's §2.4. Neither value is in the
  // paper, and none gives the paper's rate effect in this twin (measured), so `rig calibrate`
  // fits neither and says so.
  double overstress_ratio = 0.0;           // κ >= 0
  double overstress_relaxation_s = 1.0;    // τ > 0, s
};

// The container (paper §2.6): flat rigid base at z = 0, inner cylinder wall about the z axis.
struct ContainerParams {
  // <= 0: take them from the Specimen's container (88 mm × 40 mm by default).
  double diameter_mm = 0.0;
  double height_mm = 0.0;
};

// Settling of a bed (paper §2.6): random non-overlapping insertion, gravity settling.
struct BedParams {
  double particle_radius_m = 5.0e-3;       // Table 6: radii 5 mm, monodisperse
  // The radius the contact parameters are stated at; 0: at particle_radius_m itself. A bed of
  // other particles scales Δγ and f0 from it (resolution_scaling.hpp). A calibration's values
  // are stated at the radius it was fitted at, which replaying it at another radius sets here.
  double parameters_radius_m = 0.0;
  double radius_spread = 0.0;              // relative uniform spread of radii (0 = monodisperse)
  int particle_count = 0;                  // 0: chosen so the settled bed reaches the specimen height
  double packing_fraction_guess = 0.57;    // first guess for the count (measured on default beds)
  int count_iterations = 3;                // re-settle with a corrected count at most this often
  double insertion_packing = 0.25;         // solid fraction of the random cloud before settling
  double settle_ke_fraction = 0.01;        // §2.6: mean KE below 1 % of its peak ...
  double settle_hold_s = 0.05;             // ... and staying there this long ("prescribed duration")
  double settle_min_s = 0.1;               // §2.6: beds settled 0.1–0.2 s at least
  double settle_max_s = 3.0;               // give up (error) after this much simulated time
  bool tune_density = true;                // Table 9: particle density tuned to the bulk density
  double density_tolerance = 0.02;         // ±2 % (§2.5)
  double surface_probe_mm = 2.0;           // grid of the surface-height probes (bed height)
  // Settle without friction, rolling friction and adhesion on the soil's and the container's
  // contacts (the replay then has them all): the spheres pack densely, as a specimen tamped
  // into its container (paper §2.2) is packed, instead of the loose pack that a cohesive,
  // frictional pour settles into. The count and density tuning still reach the specimen's
  // height and bulk density (Table 9), with more, lighter particles. Off by default: the
  // paper's §2.6 settles with the contact parameters of the test.
  bool frictionless_settling = false;
};

// The largest extraction speed-up validated as quasi-static (ReplayParams::extraction_speedup).
inline constexpr double kQuasiStaticSpeedupMax = 10.0;

// Protocol replay (paper §2.6).
struct ReplayParams {
  // Quasi-static speed-up of the extraction (1 = real speed, the default). A factor s
  // multiplies the extraction speed. With the elastic–plastic rolling spring on all three
  // contact families it is quasi-static up to kQuasiStaticSpeedupMax: sandy loam 15 %,
  // G = 2.49 MPa, Δγ 0.75 J/m² and f0 −0.61 N on the soil's and the tool's contacts, 6 seeds
  // on the same beds, 10 mm of extraction: the seed-mean adhesion peak +2.4 % at ×5 and
  // ×10 (median seed +0.4 %, one seed +21 %), the compressive peak identical (it comes
  // before the extraction); tests/sim/speedup_slow.cpp checks ×2, ×4 and ×10 within 3 % on a
  // small bed (−0.25, +0.34, −2.55 %). With the constant-torque rolling it is not (−12 % at ×2, about 1.7× at ×100:
  // the torque's creep depends on the rate). validate() refuses any other speed-up unless
  // allow_unvalidated_speedup is set (quick tests).
  double extraction_speedup = 1.0;
  bool allow_unvalidated_speedup = false;
  // Replay only the first this-many mm of the extraction (0 = the whole stroke back to the
  // contact point). The adhesion peak comes early in the pull-out (Fig. 7; in the twin at
  // 5 mm/min within the first 1.6–3.5 mm): a window keeps the real speed and cuts the cost
  // of a run about sixfold. Its effect on the peak is measured, not assumed:
  // `bench_extraction_window` (tools/bench_sim/window_study.cpp).
  double extraction_window_mm = 0.0;
  // End the extraction once no particle has touched the tool over this much extraction
  // travel (0: always run back to the contact point). With no particle on it the tool
  // force is exactly zero and the tool only moves away from the bed, so the peaks and the
  // extraction work do not change (tests/sim/extraction_end_test.cpp compares with full runs);
  // the simulated curve then ends there instead of at the contact point.
  double end_when_free_mm = 1.0;
  double approach_gap_mm = 0.0;            // start this far above the first geometric touch
  std::size_t curve_max_points = 4000;     // decimated curve length (min/max per bucket kept)
  // The recorded force is the mean of the per-step axial force over this window, as the
  // CI-600A's A/D averages (menu 2102: 10–200 readings/s; 0.01 s = 100/s). Contacts on the
  // stiff EEPA unloading lines ring at ~1 kHz with little damping; the raw per-step force
  // is noisy at ±0.1 N and its extreme would be the noise, not the adhesion. 0 = raw.
  double force_average_s = 0.01;
  double vtk_interval_s = 0.0;             // 0: no VTK output
  std::string vtk_dir;                     // where VTK files go (empty: none)
  double progress_interval_s = 5.0;        // wall seconds between progress reports
};

// The excess pore pressure of the specimen's water (rig/sim/pore_field.hpp; sim/README.md
// "Rate behaviour"): the bed-scale mechanism by which penetration faster than the water
// drains meets more resistance. Neither value is in the paper; both are calibrated from
// trials at two or more speeds (`rig calibrate --speed 500 --speed 50`).
struct PoreParams {
  // M, Pa: the pore fluid's storage modulus (1/M the mixture's storage per unit pressure;
  // water with occluded air). 0 (default) = no pore field: the skeleton alone, drained at
  // every speed.
  double storage_modulus_pa = 0.0;
  bool enabled() const { return storage_modulus_pa > 0; }  // the field is on (M > 0)
  // c_v, m²/s: k M / γ_w, the fluid storage's coefficient of consolidation. The bed drains
  // with Biot's c_v K / (K + M), K the skeleton's constrained modulus (an outcome of the
  // coupling: slower for a soft skeleton); the drainage number V = v d / c (cone base
  // diameter d, speed v) sets how undrained a penetration is. 1e-4 m²/s: the upper end of a
  // silty soil's 1e-6–1e-4 (an unsaturated specimen drains fast).
  double consolidation_m2_s = 1.0e-4;
  // The field's cell, mm: about two particle diameters (the mixture's continuum scale;
  // rig/sim/pore_field.hpp says why not finer).
  double cell_mm = 11.0;
};

// Where the empirical rate law acts (sim/README.md "Rate law").
enum class RateLaw {
  // The compressive part of the cone's axial reaction, in every phase: F_twin = s·F where
  // F > 0, F where F ≤ 0. The bed is the reference speed's; the tension, and so the adhesion,
  // is the rate-independent twin's at any speed. What `rig calibrate` fits.
  compressive_resistance,
  // The soil's shear modulus in the approach and the penetration (every spring of every soil
  // contact). Measured to leave its mark on the pull-out (sim/README.md "Rate law"); kept for
  // the calibrations that were fitted with it.
  soil_stiffness,
};
std::string_view to_string(RateLaw l);

// The soil's empirical rate law (sim/README.md "Rate law"). The twin's skeleton of elastic–
// plastic spheres is rate-independent between 50 and 500 mm/min (measured: 3 % on the same
// beds), where the specimens' compression rises with the speed (paper Tables 10 and 11:
// 500/50 = 1.2–2.6 per condition). No physical mechanism built into the twin gives that
// (contact overstress, pore field: sim/README.md "Rate behaviour"), so the rise is imposed,
// and stated as empirical:
//   s = (ε̇ / ε̇_ref)^β,  ε̇ = v_pen / D  (the cone's nominal strain rate),
// a factor on the compressive resistance (RateLaw::compressive_resistance, the default) or on
// the soil's G in the penetration (RateLaw::soil_stiffness). ε̇_ref is the speed the twin's G
// is calibrated at; β = 0 (the default) is the rate-independent twin, bit for bit. Neither
// value is in the paper: `rig calibrate` fits β per condition from trials at two or more speeds.
struct RateParams {
  double exponent = 0.0;  // β in [0, 1): compression grows slower than the speed
  // ε̇_ref, 1/s: 500 mm/min over the Ø32 mm cone base (Table 3), the speed of Table 10 at
  // which the twin's G has been calibrated since it had one.
  double reference_strain_rate_per_s = 500.0 / 60.0 / 32.0;
  RateLaw acts_on = RateLaw::compressive_resistance;
  bool active() const { return exponent != 0.0; }
  // (ε̇ / ε̇_ref)^β for a penetration at speed_mm_min with a cone of base diameter
  // cone_diameter_mm: exactly 1 when β = 0.
  double factor(double speed_mm_min, double cone_diameter_mm) const;
  // The law's factor on the soil's G, 1 unless it acts there.
  double stiffness_factor(double speed_mm_min, double cone_diameter_mm) const {
    return acts_on == RateLaw::soil_stiffness ? factor(speed_mm_min, cone_diameter_mm) : 1.0;
  }
  // The law's factor on the compressive resistance, 1 unless it acts there.
  double resistance_factor(double speed_mm_min, double cone_diameter_mm) const {
    return acts_on == RateLaw::compressive_resistance ? factor(speed_mm_min, cone_diameter_mm) : 1.0;
  }
};

struct NumericsParams {
  double rayleigh_fraction = 0.2;          // §2.6: dt = 20 % of the Rayleigh time step
  double fixed_dt_s = 0.0;                 // > 0 overrides the Rayleigh rule
  double skin_m = 0.5e-3;                  // Verlet skin (list rebuilt when a particle moved skin/2)
  double gravity_m_s2 = 9.80665;           // standard gravity
  // Density (mass) scaling of the replay (not of the settling): every particle's inertia ×
  // this, its weight kept (gravity ÷ this), so the Rayleigh step grows by its square root
  // and the run takes that many times fewer steps. Justified while the flow stays
  // quasi-static: the run reports the inertial number I = γ̇ d √(ρ/p) at both peaks and a
  // scaled run fails when one exceeds inertial_number_max (sim/README.md "Density scaling").
  // 1: no scaling, the twin as before bit for bit.
  double density_scale = 1.0;
  double inertial_number_max = 1e-3;       // GDR MiDi (2004): the quasi-static regime, I < 1e-3
};

struct TwinParams {
  std::string name = "sandy-loam";
  Material soil;                            // shear modulus default 3e6 Pa: sim/README.md "Defaults"
  Material steel{7.9e10, 0.30, 7850.0};     // Table 6: ν steel 0.3; G of steel 79 GPa (E ≈ 205 GPa)
  ContactParams particle_particle;          // soil–soil (Table 6/7)
  ContactParams particle_container;         // soil–container wall and base (soil–steel values)
  ContactParams particle_tool;              // soil–steel cone and cylinder: calibrated Δγ, f0
  ContainerParams container;
  common::ConeGeometry cone;                // Table 3 (rig/common/cone.hpp)
  BedParams bed;
  ReplayParams replay;
  PoreParams pore;
  RateParams rate;
  NumericsParams numerics;

  // Named sets: "sandy-loam" (Table 6), "cohesive" (Table 7, sandy clay loam and loam).
  static TwinParams named(std::string_view name);
  static std::vector<std::string> names();
  // Overlay keys from JSON / TOML text on top of *this (unknown keys and bad values throw
  // std::invalid_argument naming the key). A "base" key picks a named set first.
  static TwinParams from_json(std::string_view json_text);
  static TwinParams from_toml(std::string_view toml_text);
  static TwinParams from_file(const std::string& path);  // .toml or .json by extension
  void apply_json(std::string_view json_text);
  // key=value with a dotted key, e.g. "particle_tool.surface_energy_j_m2=0.4".
  void set(std::string_view key, std::string_view value);
  // The same from one "key=value" string (a --set option); std::invalid_argument without '='.
  void assign(std::string_view key_equals_value);
  std::string to_json() const;  // complete, pretty-printed
  std::string to_toml() const;
};

// Throws std::invalid_argument naming the offending key and the allowed range.
void validate(const ContactParams& c, std::string_view where);
void validate(const TwinParams& p);

// Rayleigh time step π R √(ρ/G) / (0.1631 ν + 0.8766) (paper §2.6: dt a fraction of it), s.
double rayleigh_time_step_s(double radius_m, double density_kg_m3, double shear_modulus_pa,
                            double poisson);

std::string_view to_string(NormalModel m);
std::string_view to_string(DampingMode m);
std::string_view to_string(RollingModel m);

}  // namespace rig::sim
