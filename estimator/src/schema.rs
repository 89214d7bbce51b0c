//! The parameter schema: every estimator parameter declared once.
//!
//! [`for_each_param!`](crate::for_each_param) holds one row per parameter, grouped as `Params`
//! groups them, in the order of the FMU's model description:
//!
//! ```text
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
//!   the parameter belongs to; the description is the FMU's.
//!
//! Rules between parameters (`p_max > p_min`, the linkage's reach, ...) stay
//! hand-written in [`crate::validation`].
//!
//! The macro hands the table to a callback macro, so each consumer turns the
//! same rows into its own code: in this crate the `Default`s, `cast`s, the
//! bound checks and [`crate::params::SPECS`]; in the FMU the variable rows;
//! in the C API the conversions to and from the `mech_*_params` structs.
//! Every consumer builds struct literals without `..`, so a field that is in a
//! struct but not in the table (or the other way round) does not compile.
//!
//! [`SpringKind`]: crate::params::SpringKind

/// Calls `$callback! { ($($arg)*) top { rows } $(group: Struct = c_struct { rows })* }`
/// with the parameter table (see the [module](crate::schema) for the row format).
#[macro_export]
macro_rules! for_each_param {
    ($callback:ident $(, $arg:tt)*) => {
        $callback! { ($($arg)*)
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
                P1_offset: Real = 0.0;
                    310, Tunable, "Pa", "kPa",
                    [finite, at_least(-20e3, "must be a finite zero offset of at most 20 kPa in magnitude"),
                     at_most(20e3, "must be a finite zero offset of at most 20 kPa in magnitude")],
                    "Eq. 25",
                    "Zero offset of the P1 sensor (its reading above the true pressure), subtracted from every P1 sample; mechano calibrate --force measures it with the active chamber vented";
            }
            actuator: Actuator = mech_actuator_params {
                A_eff: Real = core::f64::consts::PI * 0.025 * 0.025 / 4.0;
                    400, Fixed, "m2", "mm2", [positive], "Eq. 25",
                    "Effective piston area at y = 0: F_a = A_eff(y) (P1 - P2) (paper: pi d^2/4)";
                dA_eff_dy: Real = 0.0;
                    401, Fixed, "m2/m", "mm2/mm", [finite], "Eq. 25",
                    "Change of the piston area with extension: A_eff(y) = A_eff + dA_eff_dy y (0: the paper's constant area)";
                C_tube: Real = 0.0;
                    402, Tunable, "m3/(s Pa)", "dm3/(s bar)", [non_negative], "Eq. 25",
                    "Sonic conductance of the tube between the P1 sensor and the active chamber; F_a uses the chamber pressure P1 - dP of that flow (0: sensor on the chamber, no drop)";
                tau_line: Real = 0.0;
                    403, Tunable, "s", "ms", [non_negative], "Eq. 25",
                    "Time constant of the line to the P1 sensor (its transit time l/c); F_a uses P1 + tau_line dP1/dt (0: no line)";
            }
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
            observer: ObserverParams = mech_observer_params {
                K_O: Real = 100.0;
                    600, Tunable, "1/s", "", [positive], "Eq. 30-32",
                    "Momentum-observer gain K_O (Eq. 30-32)";
                dt: Real = 1e-3;
                    601, Fixed, "s", "ms", [positive], "Eq. 27-34",
                    "Internal sample period; each fmi2DoStep runs whole periods";
                omega_v: Real = 400.0;
                    602, Tunable, "rad/s", "", [positive], "Eq. 27-34",
                    "Bandwidth of the velocity filter";
                omega_max: Real = 400.0;
                    606, Tunable, "rad/s", "", [positive], "Eq. 27-34",
                    "Highest bandwidth of the velocity filter during a force transient; at most omega_v keeps it fixed";
                K_max: Real = 500.0;
                    603, Tunable, "1/s", "", [positive], "Eq. 27-34",
                    "Highest observer gain during a force transient; at most K_O keeps the gain fixed at K_O";
                n_sigma: Real = 3.0;
                    604, Tunable, "", "", [positive], "Eq. 27-34",
                    "Transient threshold: the mean innovation must exceed this many of its standard deviations before the observer gain rises";
                sigma_model: Real = 0.05;
                    605, Tunable, "N", "", [non_negative], "Eq. 34",
                    "Model part of F_e_sigma (friction, spring-law misfit), N";
            }
            detect: DetectParams = mech_detect_params {
                mu_cd: Real = 1.0;
                    700, Tunable, "N", "", [positive], "",
                    "Contact threshold mu_cd";
                hysteresis: Real = 0.3;
                    701, Tunable, "N", "", [non_negative], "",
                    "Release hysteresis: contact ends below mu_cd - hysteresis";
                debounce: Real = 0.002;
                    702, Tunable, "s", "ms", [non_negative], "",
                    "Time a threshold crossing must persist";
                mu_cld: Real = -50.0;
                    703, Tunable, "N/s", "", [finite, below(0.0, "must be negative (a force drop rate)")], "",
                    "Contact-loss threshold mu_cld on the filtered dF_e/dt (negative)";
                tau_fdot: Real = 0.01;
                    704, Tunable, "s", "ms", [non_negative], "",
                    "Time constant of the dF_e/dt low-pass (0 = raw difference)";
                min_travel: Real = 0.5e-3;
                    705, Tunable, "m", "mm", [positive], "",
                    "Compression after onset before the stiffness is reported valid";
                loss_arm: Real = 0.05;
                    707, Tunable, "s", "ms", [non_negative], "",
                    "Time after the contact onset before a contact loss can be declared (the bounce of an impact is not a loss)";
                forgetting: Real = 1.0;
                    706, Tunable, "", "", [positive, at_most(1.0, "must not exceed 1")], "",
                    "Forgetting factor of the stiffness fit (1 = plain least squares)";
                loss_depth: Real = 0.2;
                    708, Tunable, "", "", [non_negative, below(1.0, "must be below 1 (a fraction of the force before the drop)")], "Fig. 18",
                    "Contact loss also needs F_e to fall this fraction below its level before the drop (a lost object takes all of the force; valve and ringing dips take less)";
                loss_travel: Real = 0.5e-3;
                    709, Tunable, "m", "mm", [non_negative], "Fig. 18",
                    "Contact loss also needs the fingertip to have closed this far since the fall began (a lost object no longer stops the fingers; a dip of the estimate moves them less)";
            }
            passive: PassiveParams = mech_passive_params {
                leak_threshold: Real = 1e-3;
                    800, Tunable, "m", "mm", [positive], "",
                    "Displacement disagreement |y1 - y2| that counts towards a leak";
                leak_time: Real = 0.5;
                    801, Tunable, "s", "ms", [non_negative], "",
                    "How long the disagreement must persist";
                noise_p1: Real = 50.0;
                    802, Tunable, "Pa", "kPa", [positive], "",
                    "Standard deviation of the P1 sensor noise";
                noise_p2: Real = 50.0;
                    803, Tunable, "Pa", "kPa", [positive], "",
                    "Standard deviation of the P2 sensor noise";
                settle_time: Real = 5.0;
                    804, Tunable, "s", "ms", [non_negative], "",
                    "After sealing, the passive reference keeps following the samples this long";
            }
            faults: FaultParams = mech_fault_params {
                stuck_readings: Real = 0.0;
                    900, Tunable, "", "", [non_negative], "",
                    "A reading equal to this many readings before it is a stuck sensor or a dropout (0 = off; needs a sensor whose noise exceeds its resolution)";
                max_rate_p1: Real = 0.0;
                    901, Tunable, "Pa/s", "kPa/s", [non_negative], "",
                    "Fastest physical change of P1; a larger jump (plus 10 passive.noise_p1) is a spike (0 = off)";
                max_rate_p2: Real = 0.0;
                    902, Tunable, "Pa/s", "kPa/s", [non_negative], "",
                    "Fastest physical change of P2; a larger jump (plus 10 passive.noise_p2) is a spike (0 = off)";
                step_time: Real = 0.0;
                    903, Tunable, "s", "ms", [non_negative], "",
                    "A jumped level persisting this long is an offset step and is compensated (0 = never)";
            }
            stop: StopParams = mech_stop_params {
                y_min: Real = -15e-3;
                    1000, Tunable, "m", "mm", [finite], "",
                    "Lower stroke limit of the slider (fingers open)";
                y_max: Real = 10e-3;
                    1001, Tunable, "m", "mm", [finite], "",
                    "Upper stroke limit of the slider (fingers closed)";
                band: Real = 0.5e-3;
                    1002, Tunable, "m", "mm", [non_negative], "",
                    "Distance from a stroke limit within which the slider counts as at the stop";
                hold: Real = 0.05;
                    1003, Tunable, "s", "ms", [non_negative], "",
                    "How long the stop state outlasts the band (the ringing after an impact)";
            }
        }
    };
}
