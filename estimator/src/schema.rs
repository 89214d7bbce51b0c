//! The parameter schema: every estimator parameter declared once.
//!
//! [`for_each_param!`](crate::for_each_param) holds one row per parameter, grouped as `Params`
//! groups them. A row is the parameter's only declaration: the Rust field,
//! the C field, the FMU variable, the TOML key, the default and the bound
//! checks are all generated from it.
//!
//! ```text
//! /// Optional documentation: why this default, what it trades (Rust docs only).
//! name: Kind = default;
//!     value reference, variability, "SI unit", "display unit", [rules], "equation",
//!     "one-line description";
//! ```
//!
//! - `Kind` is `Real` (the scalar `T`), `Bool` or `Spring` ([`SpringKind`],
//!   an FMI Integer 0..=2);
//! - the default is an f64 (or bool, or `SpringKind`) expression: the value of
//!   `Params::<f64>::default()`;
//! - the value reference is the FMU's (fixed: importers store it), the
//!   variability `Fixed` or `Tunable` (see `fmu/src/variables.rs` for why);
//! - the rules are the simple, one-parameter checks of
//!   [`crate::validation`], applied in this order: `finite`, `positive`,
//!   `non_negative`, `below(x, "message")` (`< x`), `at_most(x, "message")`
//!   (`<= x`), `at_least(x, "message")` (`>= x`). Each also gives the FMU's
//!   `min`/`max` attribute (`positive` and `non_negative` give `min = 0`,
//!   `at_least` a `min`, `below` and `at_most` a `max`);
//!   `fmi_min(x)`/`fmi_max(x)` set an attribute with no check of their own;
//! - the equation is the paper's (or `docs/corrections.md`'s "ERRATA n")
//!   the parameter belongs to; the description is the FMU's, and the first
//!   line of the field's documentation in Rust and in C.
//!
//! A group is its documentation, then `group: RustStruct = c_struct { rows }`:
//! the `Params` field, the Rust struct ([`crate::params`] generates it, and
//! the physics modules re-export it: `crate::bellows::Bellows`, ...), and its
//! `#[repr(C)]` mirror in `capi-core` (the C header's struct). The first
//! documentation line is the title, shared by both structs; the rest
//! documents the Rust struct only. The rows under `top` are fields of
//! `Params` itself, and the documentation before `top` is `Params`'s.
//!
//! **Order is layout.** The rows' order is the field order of the Rust
//! structs (hence of their serde form, which FMU states store) and of the
//! C structs (hence of the C ABI), and also the order of the FMU's model
//! description and of `validate()`'s checks. Append a new row at the end of
//! its group and a new group at the end: a row moved or inserted in the
//! middle changes the C ABI of every later field.
//!
//! Rules between parameters (`p_max > p_min`, the linkage's reach, ...) stay
//! hand-written in [`crate::validation`].
//!
//! The macro hands the table to a callback macro, so each consumer turns the
//! same rows into its own code: in this crate the structs, `Default`s,
//! `cast`s, the bound checks and [`crate::params::SPECS`]; in the FMU the
//! variable rows; in the C API the `mech_*_params` structs and the
//! conversions to and from them. A consumer matches each row and group with
//! its `$(#[$doc:meta])*` in front (most ignore it).
//!
//! [`SpringKind`]: crate::params::SpringKind

/// Calls `$callback! { ($($arg)*) #[docs] top { rows } $(#[docs] group: Struct = c_struct { rows })* }`
/// with the parameter table (see the [module](crate::schema) for the row format).
#[macro_export]
macro_rules! for_each_param {
    ($callback:ident $(, $arg:tt)*) => {
        $callback! { ($($arg)*)
            /// Every estimator parameter, grouped as the FMU names them.
            ///
            /// The facts of each parameter (FMI name, value reference, unit, bounds,
            /// default, variability, equation, documentation) are declared once, in
            /// [`crate::schema`]; this struct, its groups, `Default`, `cast` and the
            /// bound checks are generated from there.
            ///
            /// # Defaults
            ///
            /// The paper's gripper where the paper gives numbers, documented choices elsewhere:
            ///
            /// - bellows of Table 1, A_eff = π d²/4 = 4.909 cm² (Eq. 25 text);
            /// - S = 58.658 mm (Fig. 11 calibration, in m: ERRATA 5), S1 = S (the two
            ///   chambers are the same bellows; calibrate S1 separately if the tubing differs);
            /// - P0 = 101 325 Pa, taken again from the first sample (`tare_at_init`);
            /// - k_a = 2316.7 N/m (measured, Fig. 10b), linear spring model as in Eq. 24;
            /// - τ_th = 0: the paper's isothermal Eq. 22 (set it to the chamber's thermal
            ///   time constant to correct fast strokes, ERRATA 6);
            /// - XGZP6847 range −100…+300 kPa gauge: 1.325…401.325 kPa absolute at
            ///   standard atmosphere;
            /// - K_O = 100 1/s: a 10 ms force time constant (Eq. 32). The inflation
            ///   valve raises a grip force at up to ~100 N/s, which a 20 ms observer
            ///   (K_O = 50) trails by more than 1 N (co-simulated against the plant,
            ///   Fig. 13 scenario: max error 1.41 N at 50, 0.92 N at 100); the price is
            ///   about twice the force noise; K_O T = 0.1;
            /// - transients (`observer.K_max`, `n_sigma`, `omega_max`, [`crate::observer`]):
            ///   the gain rises to K_max = 500 1/s when the mean innovation leaves 3 of its
            ///   standard deviations. Measured on the demo's recorded runs against the
            ///   fixed K_O = 100: Fig. 13 spring p99 error 0.66 → 0.59 N, std 0.186 →
            ///   0.172 N; grasp cycles max 1.05 → 1.00 N. Scheduling the velocity
            ///   filter's bandwidth too (ω up to 1200 rad/s) made the spring's onset
            ///   overshoot to 6.2 N, so `omega_max` defaults to ω_v (off);
            /// - ω_v = 400 rad/s: the default linkage's small-signal modes
            ///   √(k_a (∂y/∂θ)²/M) span 25–90 rad/s over |y| ≤ 10 mm, and the type-2
            ///   loop follows 90 rad/s within 5 %; ẏ lags 4.6 ms on accelerations, ŷ
            ///   not at all on ramps; σ_ŷ = 0.65 σ_y and σ_ẏ = 124 σ_y per second
            ///   ([`crate::filter`]); for 50 Pa of sensor noise at rest that is
            ///   σ_y = 19 µm and σ_F = 31 mN (16 mN at K_O = 50), mostly from the momentum term
            ///   (measured in `tests/noise.rs`; ω_v = 100 rad/s would give less noise
            ///   but a 20 % tracking error at the linkage's modes).
            top {
                p_atm: Real = 101_325.0;
                    100, Tunable, "Pa", "kPa", [positive], "ERRATA 5",
                    "Atmospheric pressure, added to gauge inputs (ERRATA 5)";
                gauge_inputs: Bool = false;
                    101, Fixed, "", "", [], "ERRATA 5",
                    "P1 and P2 are gauge pressures (true) or absolute (false)";
                p_min: Real = 1_325.0;
                    102, Tunable, "Pa", "kPa", [positive], "ERRATA 5",
                    "Lowest plausible absolute sensor pressure; below is a sensor fault";
                p_max: Real = 401_325.0;
                    103, Tunable, "Pa", "kPa", [positive], "ERRATA 5",
                    "Highest plausible absolute sensor pressure; above is a sensor fault";
            }
            /// Geometry and material of one bellows (paper Table 1), SI units.
            ///
            /// Defaults: the paper's LDPE bellows: d = 25 mm, t = 0.5 mm, N = 5, D0 = 32 mm,
            /// h0 = 6 mm, E = 172 MPa, mu = 0.439. The mechanics are in [`crate::bellows`].
            bellows: Bellows = mech_bellows_params {
                d: Real = 0.025;
                    200, Fixed, "m", "mm", [positive], "Table 1",
                    "Inner (clamped) diameter d";
                t: Real = 0.0005;
                    201, Fixed, "m", "mm", [positive], "Table 1",
                    "Wall thickness t";
                N: Real = 5.0;
                    202, Fixed, "", "", [positive, fmi_min(1.0)], "Table 1",
                    "Number of convolutions N";
                D0: Real = 0.032;
                    203, Fixed, "m", "mm", [positive], "Table 1",
                    "Initial outer diameter D0";
                h0: Real = 0.006;
                    204, Fixed, "m", "mm", [positive], "Table 1",
                    "Initial length of one convolution h0";
                E: Real = 172e6;
                    205, Fixed, "Pa", "kPa", [positive], "Table 1",
                    "Young's modulus E of the wall";
                mu: Real = 0.439;
                    206, Fixed, "", "", [non_negative, below(0.5, "must be below 0.5")], "Table 1",
                    "Poisson's ratio of the wall";
            }
            /// Calibration constants, SI units (the `[calib]` table of `calibration.toml`).
            calib: Calib = mech_calib_params {
                S: Real = 0.058658;
                    300, Tunable, "m", "mm", [positive], "Eq. 22",
                    "Effective length of the passive chamber S2 = N h0 + S_inactive (Eq. 22, ERRATA 5)";
                P0: Real = 101_325.0;
                    301, Tunable, "Pa", "kPa", [positive], "Eq. 22",
                    "Rest pressure of the passive chamber P0,2 (absolute)";
                tare_at_init: Bool = true;
                    302, Fixed, "", "", [], "Eq. 22",
                    "Take P0,2 from the first valid P2 sample (gripper at rest at start-up)";
                tau_th: Real = 0.0;
                    303, Tunable, "s", "ms", [non_negative], "ERRATA 6",
                    "Thermal time constant of the sealed chamber; 0 = isothermal Eq. 22 (ERRATA 6)";
                S1: Real = 0.058658;
                    304, Tunable, "m", "mm", [positive], "Eq. 22",
                    "Effective length of the active chamber S1 (passive-mode second measurement)";
                spring_model: Spring = $crate::params::SpringKind::Linear;
                    305, Tunable, "", "", [fmi_min(0.0), fmi_max(2.0)], "Eq. 24",
                    "Restoring-force law: 0 linear k_a y (Eq. 24), 1 analytic F_a(y) (Eq. 16), 2 odd polynomial k1 y + k3 y^3 + k5 y^5";
                k_a: Real = 2316.7;
                    306, Tunable, "N/m", "N/mm", [positive], "Eq. 24",
                    "Linear antagonistic stiffness k_a (paper: 2.3167 N/mm)";
                k1: Real = 2316.7;
                    307, Tunable, "N/m", "N/mm", [finite], "Eq. 24",
                    "Odd polynomial: linear coefficient k1";
                k3: Real = 0.0;
                    308, Tunable, "N/m3", "", [finite], "Eq. 24",
                    "Odd polynomial: cubic coefficient k3";
                k5: Real = 0.0;
                    309, Tunable, "N/m5", "", [finite], "Eq. 24",
                    "Odd polynomial: quintic coefficient k5";
                /// Why: F_a = A_eff (P1 − P2) (Eq. 25) turns a P1 offset into a constant
                /// force that the observer reports as contact force (about 0.1 N per
                /// kPa on the paper's gripper), a bias of a held grasp. P1 has a known
                /// zero, atmospheric pressure with the active chamber vented, which the
                /// force experiment records (`mechano calibrate --force`). P2's offset
                /// has no such zero (the chamber is sealed) and is left alone: the tare
                /// of P0 absorbs it for y. The bounds are ±[`MAX_P1_OFFSET`](crate::params::MAX_P1_OFFSET).
                P1_offset: Real = 0.0;
                    310, Tunable, "Pa", "kPa",
                    [finite, at_least(-20e3, "must be a finite zero offset of at most 20 kPa in magnitude"),
                     at_most(20e3, "must be a finite zero offset of at most 20 kPa in magnitude")],
                    "Eq. 25",
                    "Zero offset of the P1 sensor (its reading above the true pressure), subtracted from every P1 sample; mechano calibrate --force measures it with the active chamber vented";
            }
            /// Actuator constants, SI units (the `[actuator]` table of `calibration.toml`).
            actuator: Actuator = mech_actuator_params {
                A_eff: Real = core::f64::consts::PI * 0.025 * 0.025 / 4.0;
                    400, Fixed, "m2", "mm2", [positive], "Eq. 25",
                    "Effective piston area at y = 0: F_a = A_eff(y) (P1 - P2) (paper: pi d^2/4)";
                /// Why: a bellows' effective area is that of its mean convolution
                /// diameter, and the convolutions change shape as the bellows extends or
                /// compresses, so the area is not quite constant over the stroke (on a
                /// rolling or convoluted bellows typically a fraction of a percent per
                /// millimetre). The paper treats it as constant; 0, the default, is that.
                /// `mechano calibrate --area` fits the slope where the data shows one.
                dA_eff_dy: Real = 0.0;
                    401, Fixed, "m2/m", "mm2/mm", [finite], "Eq. 25",
                    "Change of the piston area with extension: A_eff(y) = A_eff + dA_eff_dy y (0: the paper's constant area)";
                /// ISO 6358; 1e-8 m³/(s Pa) is 1 dm³/(s bar). Why: with the sensor on the
                /// valve manifold, the flow of an inflation puts the manifold kilopascals
                /// above the chamber, and F_a (Eq. 25) from the manifold's reading is then
                /// read by the observer as a contact ([`crate::tube`]). With C set, F_a uses
                /// the chamber pressure P1 − ΔP of the flow the chamber shows (T1–T2
                /// there). 0, the default, is the paper's sensor on the chamber: no
                /// correction. The catalogue values of a tube and its push-in fittings are
                /// the number to enter.
                C_tube: Real = 0.0;
                    402, Tunable, "m3/(s Pa)", "dm3/(s bar)", [non_negative], "Eq. 25",
                    "Sonic conductance of the tube between the P1 sensor and the active chamber; F_a uses the chamber pressure P1 - dP of that flow (0: sensor on the chamber, no drop)";
                /// About the line's acoustic transit time ℓ/c (1.5 ms for 0.5 m). Why: the
                /// reading lags the pressure by τ, P1 ≈ P(t − τ) ≈ P − τ Ṗ, so while the
                /// chamber fills at 1 kPa/ms it reads 1.5 kPa low, the same order as the
                /// tube's drop of the opposite sign; F_a uses P1 + τ Ṗ1 − ΔP
                /// ([`crate::tube`]). 0, the default, is no line.
                tau_line: Real = 0.0;
                    403, Tunable, "s", "ms", [non_negative], "Eq. 25",
                    "Time constant of the line to the P1 sensor (its transit time l/c); F_a uses P1 + tau_line dP1/dt (0: no line)";
            }
            /// Geometry and mass properties of one side of the linkage (paper Table 2), SI units.
            ///
            /// Defaults: a plausible gripper (the paper gives no geometry): R = 20 mm, L = 30 mm,
            /// l = 50 mm, θ0 = 90°, y_C = √(L² − R²) so that y = 0 at θ = 90°.
            ///
            /// Choices, all parameters (the paper's Table 2 names them without values):
            /// - x_tip = 40 mm, so the fingertip sits at x_f = 40 mm at rest;
            /// - y_E = y_C: E beside C, so the parallelogram C-D-F-E has a level coupler;
            /// - centres of mass at mid-link: r_c2 = L/2, r_c4 = l/2; the bell crank B-C-D
            ///   (link 3) has most of its mass near the pivot, r_c3 = R/2 at β0 = 45°
            ///   (between CD and CB);
            /// - the finger's centre of mass 20 mm outward of D and 10 mm towards the
            ///   tip: s = −20 mm (A5 subtracts s), h = 10 mm;
            /// - masses (3D-printed PLA links, slider with bearings): m1 = 20 g,
            ///   m2 = 5 g, m3 = 10 g, m4 = 5 g, m5 = 30 g;
            /// - slender-bar inertias m len²/12: I2 with L, I4 with l, and I3 with the
            ///   bell crank's longest arm l.
            ///
            /// Over the working stroke |y| ≤ 10 mm this gives θ ∈ [45.4°, 115.0°] and
            /// x_f ∈ [4.9, 61.1] mm, well inside the reach y ∈ (−27.6, 12.4) mm. The
            /// kinematics are in [`crate::kinematics`].
            linkage: Linkage = mech_linkage_params {
                L: Real = 0.030;
                    500, Fixed, "m", "mm", [positive], "Table 2",
                    "|AB|, slider-to-crank link";
                R: Real = 0.020;
                    501, Fixed, "m", "mm", [positive], "Table 2",
                    "|CB|, crank radius";
                l: Real = 0.050;
                    502, Fixed, "m", "mm", [positive], "Table 2",
                    "|CD| = |EF|, crank pivot to finger joint";
                y_C: Real = $crate::params::y_c_default();
                    503, Fixed, "m", "mm", [finite], "Table 2",
                    "y of the fixed crank pivot C (x_C = 0, ERRATA 7)";
                theta_0: Real = core::f64::consts::FRAC_PI_2;
                    504, Fixed, "rad", "deg", [finite], "Table 2",
                    "Fixed angle between CD and CB";
                beta_0: Real = core::f64::consts::FRAC_PI_4;
                    505, Fixed, "rad", "deg", [finite], "Table 2",
                    "Fixed angle between CD and the centre of mass of link 3";
                x_tip: Real = 0.040;
                    506, Fixed, "m", "mm", [finite], "Table 2",
                    "Fingertip offset along x from joint D: x_f = l sin(theta - theta_0) + x_tip";
                /// It only shifts the potential energy.
                y_E: Real = $crate::params::y_c_default();
                    507, Fixed, "m", "mm", [finite], "Table 2",
                    "y of the fixed pivot E";
                r_c2: Real = 0.030 / 2.0;
                    508, Fixed, "m", "mm", [finite], "Table 2",
                    "Distance A to the centre of mass of link 2";
                r_c3: Real = 0.020 / 2.0;
                    509, Fixed, "m", "mm", [finite], "Table 2",
                    "Distance C to the centre of mass of link 3";
                r_c4: Real = 0.050 / 2.0;
                    510, Fixed, "m", "mm", [finite], "Table 2",
                    "Distance E to the centre of mass of link 4";
                s: Real = -0.020;
                    511, Fixed, "m", "mm", [finite], "Table 2",
                    "Offset of link 5's centre of mass from D along x (A5)";
                h: Real = 0.010;
                    512, Fixed, "m", "mm", [finite], "Table 2",
                    "Offset of link 5's centre of mass from D along y (A5)";
                m1: Real = 0.020;
                    513, Fixed, "kg", "g", [non_negative], "Table 2",
                    "Mass of the slider (link 1, shared by both sides)";
                m2: Real = 0.005;
                    514, Fixed, "kg", "g", [non_negative], "Table 2",
                    "Mass of link 2";
                m3: Real = 0.010;
                    515, Fixed, "kg", "g", [non_negative], "Table 2",
                    "Mass of link 3";
                m4: Real = 0.005;
                    516, Fixed, "kg", "g", [non_negative], "Table 2",
                    "Mass of link 4";
                m5: Real = 0.030;
                    517, Fixed, "kg", "g", [non_negative], "Table 2",
                    "Mass of the finger (link 5)";
                I2: Real = 0.005 * 0.030 * 0.030 / 12.0;
                    518, Fixed, "kg.m2", "", [non_negative], "Table 2",
                    "Moment of inertia of link 2 about its centre of mass";
                I3: Real = 0.010 * 0.050 * 0.050 / 12.0;
                    519, Fixed, "kg.m2", "", [non_negative], "Table 2",
                    "Moment of inertia of link 3 about its centre of mass";
                I4: Real = 0.005 * 0.050 * 0.050 / 12.0;
                    520, Fixed, "kg.m2", "", [non_negative], "Table 2",
                    "Moment of inertia of link 4 about its centre of mass";
            }
            /// Observer constants, SI units.
            observer: ObserverParams = mech_observer_params {
                K_O: Real = 100.0;
                    600, Tunable, "1/s", "", [positive], "Eq. 30-32",
                    "Momentum-observer gain K_O (Eq. 30-32)";
                /// `step` uses each sample's own `Input::dt`; this is the period the FMU
                /// sub-steps at.
                dt: Real = 1e-3;
                    601, Fixed, "s", "ms", [positive], "Eq. 27-34",
                    "Internal sample period; each fmi2DoStep runs whole periods";
                /// The filter is [`crate::filter`].
                omega_v: Real = 400.0;
                    602, Tunable, "rad/s", "", [positive], "Eq. 27-34",
                    "Bandwidth of the velocity filter";
                /// The schedule is in [`crate::observer`].
                omega_max: Real = 400.0;
                    606, Tunable, "rad/s", "", [positive], "Eq. 27-34",
                    "Highest bandwidth of the velocity filter during a force transient; at most omega_v keeps it fixed";
                /// The schedule is in [`crate::observer`].
                K_max: Real = 500.0;
                    603, Tunable, "1/s", "", [positive], "Eq. 27-34",
                    "Highest observer gain during a force transient; at most K_O keeps the gain fixed at K_O";
                /// The schedule is in [`crate::observer`].
                n_sigma: Real = 3.0;
                    604, Tunable, "", "", [positive], "Eq. 27-34",
                    "Transient threshold: the mean innovation must exceed this many of its standard deviations before the observer gain rises";
                sigma_model: Real = 0.05;
                    605, Tunable, "N", "", [non_negative], "Eq. 34",
                    "Model part of F_e_sigma (friction, spring-law misfit), N";
                /// (L1–L3 in [`crate::observer`]). Default false, Eq. 32 as the paper
                /// writes it. On the 200-unit tolerance study true took the F_e p99 from
                /// 0.86 / 1.22 / 1.82 N to 0.69 / 1.11 / 2.01 N (median / p95 / worst)
                /// and the onset latency from 11 / 44 / 89 to 11 / 33 / 61 ms, mostly in
                /// the free swings of passive mode, but it delays the force's response
                /// to the pressures by the filter's lag: the spring grasp's p99 rose
                /// from 0.52 to 0.57 N, and a force controller closed on F_e (the
                /// suite's force-control run on the legacy plant) rang at 18 Hz.
                lag_match: Bool = false;
                    607, Fixed, "", "", [], "Eq. 27-34",
                    "Compare the momentum with the model's prediction given the velocity filter's lag (no speed error in free swings; slower response to the pressures, not for closed force loops)";
            }
            /// Detection thresholds, SI units.
            ///
            /// The paper gives no values (ERRATA, "Missing from the paper"); the defaults
            /// are chosen for the simulated gripper and documented field by field. The
            /// rules are in [`crate::detection`].
            detect: DetectParams = mech_detect_params {
                /// Default 1 N: the paper's observer error had a 0.19 N mean, so 1 N is
                /// clear of a biased estimate at rest yet well below grasp forces of
                /// several newtons.
                mu_cd: Real = 1.0;
                    700, Tunable, "N", "", [positive], "",
                    "Contact threshold mu_cd";
                /// Default 0.3 N.
                hysteresis: Real = 0.3;
                    701, Tunable, "N", "", [non_negative], "",
                    "Release hysteresis: contact ends below mu_cd - hysteresis";
                /// Default 2 ms (2 samples at 1 kHz): the true force above μ_cd is then
                /// flagged within 0–6 ms on the demo's recorded grasps (10 ms gave 8–27 ms,
                /// over the 15 ms target), while the held-grasp noise (σ_F = 31 mN at
                /// 50 Pa) stays 30 σ below μ_cd, and stop impacts are kept out by
                /// [`crate::stop`], not by the debounce.
                debounce: Real = 0.002;
                    702, Tunable, "s", "ms", [non_negative], "",
                    "Time a threshold crossing must persist";
                /// Default −50 N/s: a 2.5 N grasp lost through the 10 ms observer gives
                /// −110…−160 N/s (co-simulated against the plant: detected 7–9 ms after the
                /// object leaves), while a held grasp with the plant's sensor noise stays
                /// above −16 N/s. Grasps weaker than about 1 N drop slower than this.
                mu_cld: Real = -50.0;
                    703, Tunable, "N/s", "", [finite, below(0.0, "must be negative (a force drop rate)")], "",
                    "Contact-loss threshold mu_cld on the filtered dF_e/dt (negative)";
                /// Default 10 ms: at 5 ms the noise of a held grasp reached −29 N/s, too
                /// close to μ_cld; 10 ms costs about 2 ms of detection latency.
                tau_fdot: Real = 0.01;
                    704, Tunable, "s", "ms", [non_negative], "",
                    "Time constant of the dF_e/dt low-pass (0 = raw difference)";
                /// Default 50 ms: a finger that hits an object at speed bounces off it and
                /// back (the Fig. 13 spring: the force is 0 for 8 ms, 14 ms after the first
                /// touch, and rings for some 60 ms), and that fast drop is not the object
                /// leaving. A real loss this early still ends the contact as a release
                /// once F_e stays below the release threshold.
                loss_arm: Real = 0.05;
                    707, Tunable, "s", "ms", [non_negative], "",
                    "Time after the contact onset before a contact loss can be declared (the bounce of an impact is not a loss)";
                /// Default 0.5 mm.
                min_travel: Real = 0.5e-3;
                    705, Tunable, "m", "mm", [positive], "",
                    "Compression after onset before the stiffness is reported valid";
                /// λ ∈ (0, 1]. Default 1.
                forgetting: Real = 1.0;
                    706, Tunable, "", "", [positive, at_most(1.0, "must not exceed 1")], "",
                    "Forgetting factor of the stiffness fit (1 = plain least squares)";
                /// Default 0.2. Why: the rate alone (μ_cld) also fires on the dips a held
                /// grasp shows when the inflation valve closes or the fingers ring: on the
                /// plant a 4 N force-controlled grasp dipped from 4.1 to 3.4 N (17 %) at
                /// −70 N/s, and the latched loss then blocked every later onset. A lost
                /// object takes all of the force: through the observer's first-order lag
                /// the estimate falls as F0 e^(−t/τ) towards 0, so 20 % is reached
                /// τ ln(1/0.8) after the loss, 2.2 ms with the 10 ms observer and 4.5 ms
                /// with a 20 ms one, about when the filtered rate crosses μ_cld anyway.
                /// 0.2 sits above the measured 17 % dip and below the 22 % a 20 ms
                /// decay reaches in the 5 samples `detection`'s tests allow.
                loss_depth: Real = 0.2;
                    708, Tunable, "", "", [non_negative, below(1.0, "must be below 1 (a fraction of the force before the drop)")], "Fig. 18",
                    "Contact loss also needs F_e to fall this fraction below its level before the drop (a lost object takes all of the force; valve and ringing dips take less)";
                /// Default 0.5 mm. Why: a lost object no longer stops the fingers, so the
                /// actuator, which held them against it, closes them at once: on the plant
                /// the tip moves in by 0.5 mm within 6–8 ms of a loss (the slider
                /// accelerates at about 10 m/s², and x_f moves some 2.8 mm per mm of y). A
                /// dip of the estimate does not move the fingers that way. The one seen on
                /// held grasps, two samples deep after an ADC step of P2, moved the tip by
                /// 0.17–0.19 mm, and a ringing dip on the spring moved it outwards. 0.5 mm
                /// is 8 times the fingertip's noise (σ_ŷ = 21 µm, times 2.8). 0 switches
                /// the check off.
                loss_travel: Real = 0.5e-3;
                    709, Tunable, "m", "mm", [non_negative], "Fig. 18",
                    "Contact loss also needs the fingertip to have closed this far since the fall began (a lost object no longer stops the fingers; a dip of the estimate moves them less)";
                /// (D1 in [`crate::detection`]). Default 150 ms. Why: a loss needs the
                /// fingertip inside x_h, the place the touch holds the fingers, which
                /// follows the tip inward at once and outward through this lag. Slow
                /// against the ringing after an impact or a push's onset (a period of
                /// 50–65 ms on the plant): an outward swing of 30 ms moves x_h by 18 %
                /// of it, and the 40-unit study had no false loss from 50 ms to 1 s
                /// (at 30 ms two pushes' ringing latched one, at 20 ms eight). Fast
                /// against a hold: an impact's overshoot, up to 1.7 mm past the hold,
                /// is 2 % of that after 0.6 s, and the loss latency of the study stays
                /// 6–9 ms; a push that held the fingers 10 mm open for 0.4 s leaves
                /// x_h 0.7 mm outside the hold.
                loss_hold_tau: Real = 0.15;
                    710, Tunable, "s", "ms", [non_negative], "Fig. 18",
                    "Contact loss also needs the fingertip closed past where the touch holds the fingers: that place follows the tip inward at once and outward through this lag (the ringing's swings move it little)";
                /// (D2 in [`crate::detection`]). Default 2. Why: F_e_sigma is calibrated
                /// (the true force lies within ±2σ of F_e 92.7–99.0 % of each whole run
                /// with an object), so an estimate within 2σ of zero is one the
                /// estimator itself cannot tell from no force. The 200-unit study's only
                /// two false contacts were such estimates (one-sample jumps to 1.3–1.5 N
                /// with σ 1.5–1.6 N); with 2 it has none. The cost, on the same 200 units'
                /// 1000 grasp runs against 0: 169 onsets later by 1–5 ms (mean 0.3 ms),
                /// none earlier, the spring impact's median onset latency 8 → 10 ms, the
                /// sponges' unchanged. 0 switches the check off.
                onset_sigmas: Real = 2.0;
                    711, Tunable, "", "", [non_negative], "",
                    "Contact onset also needs F_e this many F_e_sigma above zero (an estimate the estimator cannot tell from no force is not a contact; 0 switches the check off)";
            }
            /// Passive-mode constants, SI units.
            ///
            /// The fusion and the leak check are in [`crate::passive`].
            passive: PassiveParams = mech_passive_params {
                /// Default 1 mm: 30 times the Eq. 22 noise for 50 Pa sensor noise, a
                /// sixteenth of the stroke.
                leak_threshold: Real = 1e-3;
                    800, Tunable, "m", "mm", [positive], "",
                    "Displacement disagreement |y1 - y2| that counts towards a leak";
                /// Default 0.5 s, longer than a squeeze transient.
                leak_time: Real = 0.5;
                    801, Tunable, "s", "ms", [non_negative], "",
                    "How long the disagreement must persist";
                /// Default 50 Pa (the XGZP6847's short-term noise is not published;
                /// ±2.5 % of span is its total error band, ERRATA).
                noise_p1: Real = 50.0;
                    802, Tunable, "Pa", "kPa", [positive], "",
                    "Standard deviation of the P1 sensor noise";
                /// Default 50 Pa.
                noise_p2: Real = 50.0;
                    803, Tunable, "Pa", "kPa", [positive], "",
                    "Standard deviation of the P2 sensor noise";
                /// Meanwhile y comes from P2 alone. Default 5 s, about 5 τ_th: the inflow
                /// heats the active chamber (a fast fill from a 300 kPa supply warms it by
                /// some 30 K), and while it cools at constant volume its pressure falls by
                /// up to ~10 %, which a reference (P1_seal, y_seal) taken at sealing would
                /// read as up to 7 mm of motion (S1 ≈ 72 mm); after 5 τ_th the remainder is
                /// below 0.1 mm. 0 re-tares exactly at sealing (a chamber filled slowly).
                settle_time: Real = 5.0;
                    804, Tunable, "s", "ms", [non_negative], "",
                    "After sealing, the passive reference keeps following the samples this long";
            }
            /// Stroke limits of the slider: at a stop the stop's force is left out of F_e and no contact is declared.
            ///
            /// The rule is in [`crate::stop`].
            stop: StopParams = mech_stop_params {
                /// Default −15 mm, inside the antagonistic half-stroke of 16.1 mm (Eq. 11,
                /// ERRATA 1).
                y_min: Real = -15e-3;
                    1000, Tunable, "m", "mm", [finite], "",
                    "Lower stroke limit of the slider (fingers open)";
                /// Default 10 mm: the default linkage reaches y = 12.4 mm at θ = 0, where
                /// ∂y/∂θ vanishes (A11), so the gripper is built to stop short of it.
                y_max: Real = 10e-3;
                    1001, Tunable, "m", "mm", [finite], "",
                    "Upper stroke limit of the slider (fingers closed)";
                /// Default 0.5 mm: twice the worst ŷ error of Fig. 12 (0.23 mm), and
                /// 1.3 mm beyond the largest y of the demo's runs off the stop (8.2 mm in
                /// the free movement of Fig. 12; grasps stay below 7.7 mm).
                band: Real = 0.5e-3;
                    1002, Tunable, "m", "mm", [non_negative], "",
                    "Distance from a stroke limit within which the slider counts as at the stop";
                /// Default 50 ms: after a contact loss the slider bounces on the stop of
                /// the simulated gripper with a period of about 65 ms, out of the band for
                /// up to 45 ms each time, until the sealed chambers' damping settles it; a
                /// grasp within 50 ms of leaving a stop is not declared.
                hold: Real = 0.05;
                    1003, Tunable, "s", "ms", [non_negative], "",
                    "How long the stop state outlasts the band (the ringing after an impact)";
                /// The σ of the held estimate grows by this much per second (S3 in
                /// [`crate::stop`]). Default 2 N/s: a held estimate is ±0.5 N (1 σ) after
                /// 0.25 s, and ±2σ spans the 3 N of the hand squeezing the fingers in
                /// Fig. 17 after 0.75 s; the gate (S4) gives up an estimate contradicted
                /// by 1 N within 0.17 s, one contradicted by a stop's load of 5 N within
                /// 0.8 s.
                drift: Real = 2.0;
                    1004, Tunable, "N/s", "", [non_negative], "",
                    "How fast the external force may change unobserved at an end stop: the sigma of the estimate held there grows by this much per second";
                /// (S4, R in [`crate::stop`]): the estimate trails the force in fast
                /// motion, by the velocity filter's lag while the observer's gain is
                /// raised ([`crate::observer`]: `observer.lag_match` takes it out only at
                /// K_O, and is off by default) and by
                /// the friction the model leaves out, and at the stop the slider
                /// arrives fast and bounces. Default 6 N s/m: the estimate read −4.1 N against the hand's
                /// −3 N at 0.17 m/s, and −0.7 N against 0 at 0.12 m/s before the stop
                /// after a contact loss (the realistic and the legacy plant, Fig. 17 and
                /// 18). The same error, as a bias −c_v ẏ, is taken off the estimate the
                /// hold starts from (S2, S9).
                sigma_speed: Real = 6.0;
                    1005, Tunable, "N.s/m", "", [non_negative], "",
                    "At an end stop, the observer's error per m/s of slider speed (the velocity filter's lag, unmodelled friction): its estimate is weighted by it there, and the force held from the arrival is corrected by it";
                /// (S7 in [`crate::stop`]): a slider in the band whose |ẏ| stays at most
                /// this for `stop::REST_TIME` rests on the stop; one that then moves away
                /// from it faster has left it, and the held estimate is void. Default
                /// 10 mm/s: ẏ's noise at rest is σ_v̂ = 124 σ_y per second (the velocity
                /// filter's gain at ω_v = 400 rad/s), 2.4 mm/s at the 19 µm of Fig. 12, and
                /// |ẏ| at rest on the stop stayed below 6 mm/s on the simulated gripper;
                /// after a hand let go the slider passed 10 mm/s 6–7 ms later. A bounce
                /// crosses the band at 30–180 mm/s, and at 20 mm/s the late ringing of a
                /// squeeze against the stop still carried the stop's impulses (a 2 N
                /// error when taken for a leaving).
                v_rest: Real = 0.01;
                    1006, Tunable, "m/s", "mm/s", [non_negative], "",
                    "Speed below which a slider in the stop's band rests on the stop; leaving from rest faster than this voids the estimate held there";
            }
            /// Sensor supervision over time: 0 switches a check off, and every check is off by default.
            ///
            /// Each check needs to know the sensor. Recommended for the XGZP6847 class on
            /// a 12-bit ADC at 1 kHz with the paper's valves (the simulated gripper), and
            /// given by `FaultParams::recommended`: `stuck_readings` 50, `max_rate_p1`
            /// 4e6 Pa/s, `max_rate_p2` 2e6 Pa/s, `step_time` 0.02 s, with
            /// `passive.noise_p1` = `noise_p2` = 80 Pa. The rules are in [`crate::faults`].
            faults: FaultParams = mech_fault_params {
                /// A count, held in the scalar like every parameter.
                stuck_readings: Real = 0.0;
                    900, Tunable, "", "", [non_negative], "",
                    "A reading equal to this many readings before it is a stuck sensor or a dropout (0 = off; needs a sensor whose noise exceeds its resolution)";
                /// The simulated gripper's inflation from a 300 kPa supply through
                /// 0.1 dm³/(s bar) into 46 mL moves P1 by at most 2 kPa per millisecond,
                /// noise included; 4e6 Pa/s leaves a factor of two.
                max_rate_p1: Real = 0.0;
                    901, Tunable, "Pa/s", "kPa/s", [non_negative], "",
                    "Fastest physical change of P1; a larger jump (plus 10 passive.noise_p1) is a spike (0 = off)";
                /// P2 follows the slider (Eq. 22, ∂P2/∂y ≈ P0/S = 1.7 kPa/mm): the
                /// calibration rig moves it by at most 1.3 kPa per millisecond, a grasp by
                /// 0.6; 2e6 Pa/s.
                max_rate_p2: Real = 0.0;
                    902, Tunable, "Pa/s", "kPa/s", [non_negative], "",
                    "Fastest physical change of P2; a larger jump (plus 10 passive.noise_p2) is a spike (0 = off)";
                /// 0 never compensates: jumped readings are rejected until they come back.
                step_time: Real = 0.0;
                    903, Tunable, "s", "ms", [non_negative], "",
                    "A jumped level persisting this long is an offset step and is compensated (0 = never)";
            }
        }
    };
}
