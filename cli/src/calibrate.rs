//! `mechano calibrate`: fits, report, plots, calibration file.
use crate::area;
use crate::data::{self, Quantity};
use crate::kinematics;
use crate::plot;
use crate::Failure;
use clap::builder::TypedValueParser;
use clap::ArgGroup;
use estimator::calibration::{self, FitQuality};
use estimator::estimator::SpringKind;
use mechanoreception::calibration_file::Provenance;
use estimator::Params;
use std::path::{Path, PathBuf};

/// A fit whose correlation is below this describes the data too poorly to
/// be used (the paper's fits reach R > 0.99).
pub const MIN_R: f64 = 0.9;

/// Fit a calibration from rig measurements and write calibration.toml.
///
/// Each experiment is a CSV file whose header gives every column's unit in
/// brackets, e.g. `P2 [kPa_g],y [mm]`. Units: pressure Pa, kPa, or Pa_g,
/// kPa_g for gauge readings (--p-atm is added); length m, mm; force N; time
/// s, ms. Give any subset of the experiments; what is not measured keeps the
/// built-in value of the paper's gripper. Every file is read and every fit
/// checked before anything is written.
#[derive(clap::Args, Debug)]
#[command(
    after_help = crate::EXIT_CODES,
    group(ArgGroup::new("experiments").required(true).multiple(true)
        .args(["displacement", "displacement_active", "force", "area", "thermal", "fingertip"]))
)]
pub struct Options {
    /// Displacement experiment (Fig. 11), passive chamber: CSV `P2 [kPa_g], y [mm]`
    /// from both valves closed, the stage stepped through the stroke. Gives S and P0.
    /// Default: not measured.
    #[arg(long, value_name = "FILE", value_parser = readable_file)]
    pub displacement: Option<PathBuf>,
    /// The same experiment's active chamber: CSV `P1 [kPa_g], y [mm]`. Gives S1.
    /// Default: not measured.
    #[arg(long, value_name = "FILE", value_parser = readable_file)]
    pub displacement_active: Option<PathBuf>,
    /// Force-displacement experiment (Fig. 10), exhaust open, slow sweep: CSV
    /// `y [mm], F [N]` with F the bellows' own force, or `y [mm], F [N], P1 [kPa_g],
    /// P2 [kPa_g]` with F the raw load cell (the bellows' force is then formed with
    /// the fitted A_eff, relative to the leading rows at rest). Gives k_a and k1, k3, k5.
    /// Default: not measured.
    #[arg(long, value_name = "FILE", value_parser = readable_file)]
    pub force: Option<PathBuf>,
    /// Area experiment: stage holding the slider at a few positions, both valves
    /// closed, P1 stepped through a few levels at each: CSV `y [mm], P1 [kPa_g],
    /// P2 [kPa_g], F [N]` with F the load cell's force on the slider along +y.
    /// Gives A_eff, and its slope dA_eff_dy when the positions show one.
    /// Default: not measured (A_eff = pi d^2/4 = 4.909 cm^2, no slope).
    #[arg(long, value_name = "FILE", value_parser = readable_file)]
    pub area: Option<PathBuf>,
    /// Thermal step: both valves closed, a fast stroke, then a hold: CSV
    /// `t [s], P2 [kPa_g]`. Gives tau_th. Default: not measured (tau_th = 1 s).
    #[arg(long, value_name = "FILE", value_parser = readable_file)]
    pub thermal: Option<PathBuf>,
    /// Fingertip experiment: during the displacement experiment's staircase, a dial
    /// indicator (or laser distance sensor) on the right fingertip reads its position
    /// along x (outwards positive, any zero): CSV `y [mm], x_f [mm]`. Gives the
    /// linkage's crank radius R and pivot height y_C (Eq. A7), which set how the
    /// slider's force reaches the fingertips. Default: not measured (the drawing's
    /// R = 20 mm, y_C = 22.361 mm).
    #[arg(long, value_name = "FILE", value_parser = readable_file)]
    pub fingertip: Option<PathBuf>,
    /// The calibration file to write (TOML); its folder is created if it does
    /// not exist.
    #[arg(long, value_name = "FILE", default_value = "calibration.toml", value_parser = output_file)]
    pub out: PathBuf,
    /// Folder for the data-against-fit plots (calibration_*.png), created if it
    /// does not exist. Default: the folder of --out.
    #[arg(long, value_name = "DIR", value_parser = output_dir)]
    pub plot_dir: Option<PathBuf>,
    /// Atmospheric pressure added to gauge readings (units ending in _g), Pa.
    #[arg(long, value_name = "PA", default_value_t = 101_325.0, value_parser = positive)]
    pub p_atm: f64,
    /// Half-width of the working stroke the force fits use, mm.
    #[arg(long = "stroke", value_name = "MM", default_value_t = 8.0, value_parser = positive)]
    pub stroke_mm: f64,
    /// Order of the odd polynomial restoring force: 3 (k1 y + k3 y^3) or 5 (and k5 y^5).
    #[arg(long, value_name = "3|5", default_value_t = 5,
          value_parser = clap::builder::PossibleValuesParser::new(["3", "5"]).map(|s| s.parse::<u8>().unwrap_or(5)))]
    pub order: u8,
    /// Tare P0 to the first P2 sample when the FMU starts (true), or keep the
    /// measured P0 (false). Leave it true only if the gripper always starts at
    /// rest at y = 0. Default: true.
    #[arg(long, value_name = "true|false")]
    pub tare_at_init: Option<bool>,
}

/// `--displacement` and the other input files: a file that can be opened now.
fn readable_file(s: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    let meta = std::fs::metadata(&p).map_err(|e| format!("cannot read '{s}': {e}"))?;
    if meta.is_dir() {
        return Err(format!("'{s}' is a folder, not a CSV file"));
    }
    std::fs::File::open(&p).map_err(|e| format!("cannot read '{s}': {e}"))?;
    Ok(p)
}

/// The nearest existing ancestor of `p` must be a folder for `p` to be creatable.
fn creatable(p: &Path, s: &str) -> Result<(), String> {
    for a in p.ancestors().skip(1) {
        if a.as_os_str().is_empty() {
            return Ok(()); // relative to the working directory
        }
        if let Ok(m) = std::fs::metadata(a) {
            return if m.is_dir() {
                Ok(())
            } else {
                Err(format!("'{s}' cannot be created: '{}' is not a folder", a.display()))
            };
        }
    }
    Ok(())
}

/// `--out`: a file (not a folder) whose folder exists or can be created.
fn output_file(s: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    if s.is_empty() || p.is_dir() {
        return Err(format!("'{s}' is a folder; give a file name, e.g. '{}'", p.join("calibration.toml").display()));
    }
    creatable(&p, s)?;
    Ok(p)
}

/// `--plot-dir`: a folder, or a path where one can be created.
fn output_dir(s: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    if s.is_empty() {
        return Err("the plot folder must not be empty (use '.' for the working directory)".into());
    }
    if p.exists() && !p.is_dir() {
        return Err(format!("'{s}' exists and is not a folder"));
    }
    creatable(&p, s)?;
    Ok(p)
}

fn positive(s: &str) -> Result<f64, String> {
    s.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite() && *x > 0.0)
        .ok_or_else(|| format!("'{s}' must be a positive number"))
}

/// Creates `dir` and its parents, or says which path could not be made.
fn make_dir(dir: &Path, what: &str) -> Result<(), Failure> {
    if dir.as_os_str().is_empty() {
        return Ok(());
    }
    std::fs::create_dir_all(dir).map_err(|e| Failure::Usage(format!("cannot create the {what} '{}': {e}", dir.display())))
}

/// What a fit reports, for the console and the file's header.
struct Report {
    lines: Vec<String>,
}

fn check_quality(file: &Path, what: &str, q: &FitQuality<f64>) -> Result<(), String> {
    if !(q.r >= MIN_R) {
        return Err(format!(
            "{}: the {what} fit is too poor to use (R = {:.4} < {MIN_R}); check the data",
            file.display(),
            q.r
        ));
    }
    Ok(())
}

fn quality_text(q: &FitQuality<f64>, unit: &str, scale: f64) -> String {
    format!(
        "R = {:.5}, rms residual = {:.4} {unit}, n = {}",
        q.r,
        q.rms * scale,
        q.n
    )
}

/// A plot to draw once every fit has passed.
pub struct PlotJob {
    pub file: PathBuf,
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub points: Vec<(f64, f64)>,
    pub fit: Vec<(f64, f64)>,
}

pub fn run(o: &Options) -> Result<(), Failure> {
    let plot_dir = o
        .plot_dir
        .clone()
        .unwrap_or_else(|| o.out.parent().map(Path::to_path_buf).unwrap_or_default());
    // The folders first: a path that cannot be made is a usage error, found
    // before minutes of fitting rather than after.
    make_dir(&plot_dir, "plot folder")?;
    if let Some(parent) = o.out.parent() {
        make_dir(parent, "folder of --out")?;
    }
    fit_all(o, &plot_dir).map_err(Failure::Data)
}

/// The force file's samples: y and the bellows' own force, formed from the
/// raw load cell with `a_eff` when the file has the pressures.
struct ForceData {
    table: data::Table,
    raw: bool,
    /// Rows at rest before the sweep (raw form): their means are the zero.
    rest: usize,
}

impl ForceData {
    fn read(file: &Path, p_atm: f64) -> Result<ForceData, String> {
        use data::{col, optional};
        let table = data::read_columns(
            file,
            &[
                col("y", Quantity::Length),
                col("F", Quantity::Force),
                optional("P1", Quantity::Pressure),
                optional("P2", Quantity::Pressure),
            ],
            p_atm,
        )?;
        let raw = table.present[2];
        if table.present[2] != table.present[3] {
            return Err(format!(
                "{}: line 1: give both P1 and P2 (F is then the raw load cell) or neither (F is the bellows' own force)",
                file.display()
            ));
        }
        let mut rest = 0;
        if raw {
            // The rest is where the record starts: the leading rows before y
            // leaves its first value by more than a position sensor's noise.
            let y0 = table.rows.first().map(|r| r[0]).unwrap_or(0.0);
            rest = table.rows.iter().take_while(|r| (r[0] - y0).abs() < 0.05e-3).count();
            if rest == 0 || rest == table.rows.len() {
                return Err(format!(
                    "{}: the raw form (with P1 and P2) must start at rest, then sweep: {} of {} rows are at the first y",
                    file.display(),
                    rest,
                    table.rows.len()
                ));
            }
        }
        Ok(ForceData { table, raw, rest })
    }

    /// (y, F_bellows) with F_bellows = (F − F_rest) + A_eff(y) (P1 − P2) −
    /// [A_eff(y) (P1 − P2)]_rest, A_eff(y) = `a_eff` + `slope` y (Eq. 25 with
    /// the area the estimator will use, so that the fitted force law and the
    /// estimator's active force agree).
    fn samples(&self, a_eff: f64, slope: f64) -> Vec<(f64, f64)> {
        let rows = &self.table.rows;
        if !self.raw {
            return self.table.pairs();
        }
        let mean = |f: &dyn Fn(&Vec<f64>) -> f64| rows[..self.rest].iter().map(f).sum::<f64>() / self.rest as f64;
        let area = |y: f64| a_eff + slope * y;
        let f0 = mean(&|r| r[1]);
        let fa0 = mean(&|r| area(r[0]) * (r[2] - r[3]));
        rows.iter().map(|r| (r[0], r[1] - f0 + area(r[0]) * (r[2] - r[3]) - fa0)).collect()
    }
}

fn fit_all(o: &Options, plot_dir: &Path) -> Result<(), String> {
    let defaults = Params::<f64>::default();
    let mut params = defaults;
    if let Some(t) = o.tare_at_init {
        params.calib.tare_at_init = t;
    }
    let stroke = o.stroke_mm * 1e-3;
    let mut report = Report { lines: Vec::new() };
    let mut plots = Vec::new();

    if let Some(file) = &o.displacement {
        let (fit, plot) = fit_chamber(file, &PASSIVE, o.p_atm, plot_dir)?;
        params.calib.S = fit.s;
        params.calib.P0 = fit.p0;
        report.lines.push(format!(
            "displacement: S = {:.4} mm, P0 = {:.3} kPa; {}",
            fit.s * 1e3,
            fit.p0 * 1e-3,
            quality_text(&fit.quality, "mm", 1e3)
        ));
        plots.push(plot);
    }

    if let Some(file) = &o.displacement_active {
        let (fit, plot) = fit_chamber(file, &ACTIVE, o.p_atm, plot_dir)?;
        params.calib.S1 = fit.s;
        report.lines.push(format!(
            "active chamber: S1 = {:.4} mm (P0,1 = {:.3} kPa); {}",
            fit.s * 1e3,
            fit.p0 * 1e-3,
            quality_text(&fit.quality, "mm", 1e3)
        ));
        plots.push(plot);
    }

    let force = o.force.as_ref().map(|f| ForceData::read(f, o.p_atm).map(|d| (f, d))).transpose()?;
    let area_data = match &o.area {
        Some(file) => {
            let t = data::read_columns(
                file,
                &[
                    data::col("y", Quantity::Length),
                    data::col("P1", Quantity::Pressure),
                    data::col("P2", Quantity::Pressure),
                    data::col("F", Quantity::Force),
                ],
                o.p_atm,
            )?;
            let rows: Vec<[f64; 4]> = t.rows.iter().map(|r| [r[0], r[1], r[2], r[3]]).collect();
            Some((file, t, rows))
        }
        None => None,
    };

    // The P1 sensor's zero: in the raw force file the active chamber is
    // vented, so at rest P1 is atmospheric and its reading's excess over
    // --p-atm is the offset (calib.P1_offset).
    if let Some((file, d)) = &force {
        if d.raw {
            let rows = &d.table.rows[..d.rest];
            let offset = rows.iter().map(|r| r[2]).sum::<f64>() / rows.len() as f64 - o.p_atm;
            if !(offset.abs() <= estimator::estimator::MAX_P1_OFFSET) {
                return Err(format!(
                    "{}: P1 reads {:.3} kPa (gauge) with the active chamber vented at rest; a zero offset is at most {:.0} kPa: is the exhaust open, and is --p-atm right?",
                    file.display(),
                    offset * 1e-3,
                    estimator::estimator::MAX_P1_OFFSET * 1e-3
                ));
            }
            params.calib.P1_offset = offset;
            report.lines.push(format!(
                "force: P1 zero offset = {:+.4} kPa (mean P1 over the {} vented rows at rest, less --p-atm)",
                offset * 1e-3,
                rows.len()
            ));
        }
    }

    if let Some(file) = &o.fingertip {
        let table = data::read(file, [("y", Quantity::Length), ("x_f", Quantity::Length)], o.p_atm)?;
        let rows = table.pairs();
        let fit = kinematics::fit(&rows, &defaults.linkage).map_err(|e| sample_error(file, &table, &e))?;
        check_quality(file, "fingertip", &fit.quality)?;
        params.linkage.R = fit.R;
        params.linkage.y_C = fit.y_C;
        report.lines.push(format!(
            "fingertip: R = {:.4} ± {:.4} mm ({:+.2} %), y_C = {:.4} ± {:.4} mm ({:+.2} %) against the drawing's {:.3} and {:.3} mm; {}",
            fit.R * 1e3,
            fit.R_se * 1e3,
            (fit.R / defaults.linkage.R - 1.0) * 100.0,
            fit.y_C * 1e3,
            fit.y_C_se * 1e3,
            (fit.y_C / defaults.linkage.y_C - 1.0) * 100.0,
            defaults.linkage.R * 1e3,
            defaults.linkage.y_C * 1e3,
            quality_text(&fit.quality, "mm", 1e3)
        ));
        let got = estimator::kinematics::Linkage { R: fit.R, y_C: fit.y_C, ..defaults.linkage };
        let fixed = got.fixed_angles();
        let (lo, hi) = bounds(rows.iter().map(|r| r.0));
        plots.push(PlotJob {
            file: plot_dir.join("calibration_fingertip.png"),
            title: format!(
                "fingertip (Eq. A7): R = {:.3} mm, y_C = {:.3} mm, R = {:.5}",
                fit.R * 1e3,
                fit.y_C * 1e3,
                fit.quality.r
            ),
            x_label: "y [mm]".into(),
            y_label: "x_f (indicator) [mm]".into(),
            points: rows.iter().map(|&(y, x)| (y * 1e3, x * 1e3)).collect(),
            fit: line(lo, hi, |y| got.point_of_y(&fixed, y).map(|p| p.x_f(&got) + fit.offset).unwrap_or(f64::NAN))
                .into_iter()
                .filter(|p| p.1.is_finite())
                .map(|(y, x)| (y * 1e3, x * 1e3))
                .collect(),
        });
    }

    // The force and area fits need each other, weakly: the raw force file
    // turns pressures into force with A_eff, and the area fit corrects the
    // slider's small give under load with the bellows' force law. A few
    // rounds settle both (each changes the other by ~1 % of ~1 %).
    let mut force_fit = None;
    let mut area_fit = None;
    let rounds = if force.as_ref().is_some_and(|(_, d)| d.raw) && area_data.is_some() { 4 } else { 1 };
    for _ in 0..rounds {
        if let Some((file, d)) = &force {
            let samples = d.samples(params.actuator.A_eff, params.actuator.dA_eff_dy);
            let lin = calibration::fit_linear_spring(&samples, stroke)
                .map_err(|e| sample_error(file, &d.table, &e.to_string()))?;
            check_quality(file, "linear spring", &lin.quality)?;
            let poly = calibration::fit_odd_polynomial(&samples, stroke, o.order)
                .map_err(|e| sample_error(file, &d.table, &e.to_string()))?;
            check_quality(file, "odd polynomial", &poly.quality)?;
            params.calib.k_a = lin.k_a;
            params.calib.k1 = poly.k1;
            params.calib.k3 = poly.k3;
            params.calib.k5 = poly.k5;
            params.calib.spring_model = SpringKind::OddPolynomial;
            force_fit = Some((lin, poly, samples));
        }
        if let Some((file, t, rows)) = &area_data {
            let spring = params.spring();
            let fit = area::fit(rows, |y| spring.force(y)).map_err(|e| sample_error(file, t, &e))?;
            check_quality(file, "area", &fit.quality)?;
            // Where the data shows a slope the estimator gets it, and A_eff
            // is then its line's intercept at y = 0 (Actuator::dA_eff_dy);
            // otherwise one constant, the pooled slope over all positions.
            if fit.depends_on_y {
                params.actuator.A_eff = fit.a_at_zero;
                params.actuator.dA_eff_dy = fit.slope;
            } else {
                params.actuator.A_eff = fit.a_eff;
                params.actuator.dA_eff_dy = 0.0;
            }
            area_fit = Some(fit);
        }
    }

    if let (Some((file, d)), Some((lin, poly, samples))) = (&force, &force_fit) {
        report.lines.push(format!(
            "force: k_a = {:.4} N/mm; {}",
            lin.k_a * 1e-3,
            quality_text(&lin.quality, "N", 1.0)
        ));
        report.lines.push(format!(
            "force: k1 = {:.6e} N/m, k3 = {:.6e} N/m^3, k5 = {:.6e} N/m^5; {}",
            poly.k1,
            poly.k3,
            poly.k5,
            quality_text(&poly.quality, "N", 1.0)
        ));
        if d.raw {
            report.lines.push(format!(
                "force: {} bellows' force = load cell + A_eff(y) (P1 - P2) with A_eff(0) = {:.4} cm^2 ({})",
                file.display(),
                params.actuator.A_eff * 1e4,
                if area_fit.is_some() { "fitted" } else { "built-in: give --area to measure it" }
            ));
        }
        let points: Vec<(f64, f64)> = samples.iter().map(|&(y, f)| (y * 1e3, f)).collect();
        let (lo, hi) = bounds(samples.iter().map(|r| r.0).filter(|y| y.abs() <= stroke));
        plots.push(PlotJob {
            file: plot_dir.join("calibration_force.png"),
            title: format!(
                "Fig. 10: k_a = {:.4} N/mm (R = {:.4}), odd polynomial R = {:.4}",
                lin.k_a * 1e-3,
                lin.quality.r,
                poly.quality.r
            ),
            x_label: "y [mm]".into(),
            y_label: "F [N]".into(),
            points,
            fit: line(lo, hi, |y| poly.k1 * y + poly.k3 * y.powi(3) + poly.k5 * y.powi(5))
                .into_iter()
                .map(|(y, f)| (y * 1e3, f))
                .collect(),
        });
    }

    if let (Some((_, _, rows)), Some(fit)) = (&area_data, &area_fit) {
        let nominal = defaults.actuator.A_eff;
        report.lines.push(format!(
            "area: A_eff = {:.4} cm^2 ({:+.2} % against pi d^2/4 = {:.4} cm^2) at {} positions; {}",
            fit.a_eff * 1e4,
            (fit.a_eff / nominal - 1.0) * 100.0,
            nominal * 1e4,
            fit.positions.len(),
            quality_text(&fit.quality, "N", 1.0)
        ));
        let each: Vec<String> =
            fit.positions.iter().map(|p| format!("{:.1} mm: {:.4} (n = {})", p.y * 1e3, p.a_eff * 1e4, p.n)).collect();
        report.lines.push(format!("area: A_eff by position [cm^2]: {}", each.join(", ")));
        if fit.slope.is_finite() {
            report.lines.push(format!(
                "area: A_eff(y) = {:.4} cm^2 + y * ({:.4} ± {:.4} cm^2/mm) ({:+.3} ± {:.3} % per mm): {}",
                fit.a_at_zero * 1e4,
                fit.slope * 1e4 * 1e-3,
                fit.slope_se * 1e4 * 1e-3,
                fit.slope / fit.a_eff * 1e-3 * 100.0,
                fit.slope_se / fit.a_eff * 1e-3 * 100.0,
                if fit.depends_on_y {
                    "A_eff depends on y; the estimator uses this line (actuator.A_eff = its value at y = 0, \
                     actuator.dA_eff_dy = its slope)"
                } else {
                    "no significant dependence on y; the estimator uses one constant A_eff (the pooled value above) \
                     and actuator.dA_eff_dy = 0"
                }
            ));
        } else {
            report.lines.push(
                "area: fewer than three positions give no dependence on y; actuator.dA_eff_dy = 0".into(),
            );
        }
        // Each sample's load less its position's intercept, against P1 − P2:
        // every position falls on the one line −A_eff (P1 − P2).
        let spring = params.spring();
        let mut points = Vec::with_capacity(rows.len());
        for (k, p) in fit.positions.iter().enumerate() {
            let end = fit.positions.get(k + 1).map(|q| q.first).unwrap_or(rows.len());
            let fb = spring.force(p.y);
            for r in &rows[p.first..end] {
                points.push(((r[1] - r[2]) * 1e-3, r[3] - (spring.force(r[0]) - fb) - p.offset));
            }
        }
        let (lo, hi) = bounds(points.iter().map(|p| p.0));
        plots.push(PlotJob {
            file: plot_dir.join("calibration_area.png"),
            title: format!(
                "area: A_eff = {:.4} cm^2, R = {:.5}, {} positions",
                fit.a_eff * 1e4,
                fit.quality.r,
                fit.positions.len()
            ),
            x_label: "P1 - P2 [kPa]".into(),
            y_label: "load - its value at P1 = P2 [N]".into(),
            points,
            fit: line(lo, hi, |dp| -fit.a_eff * dp * 1e3),
        });
    }

    if let Some(file) = &o.thermal {
        let table = data::read(file, [("t", Quantity::Time), ("P2", Quantity::Pressure)], o.p_atm)?;
        let rows = table.pairs();
        let relax = relaxation(&rows);
        let fit = calibration::fit_tau_th(relax).map_err(|e| sample_error(file, &table, &e.to_string()))?;
        check_quality(file, "thermal relaxation", &fit.quality)?;
        params.calib.tau_th = fit.tau_th;
        report.lines.push(format!(
            "thermal: tau_th = {:.4} s (settles at {:.3} kPa, step {:.3} kPa); {}",
            fit.tau_th,
            fit.p_inf * 1e-3,
            fit.p_step * 1e-3,
            quality_text(&fit.quality, "Pa", 1.0)
        ));
        let points: Vec<(f64, f64)> = rows.iter().map(|&(t, p)| (t, p * 1e-3)).collect();
        let (lo, hi) = bounds(relax.iter().map(|r| r.0));
        plots.push(PlotJob {
            file: plot_dir.join("calibration_thermal.png"),
            title: format!("sealed-chamber step: tau_th = {:.3} s, R = {:.4}", fit.tau_th, fit.quality.r),
            x_label: "t [s]".into(),
            y_label: "P2 [kPa]".into(),
            points,
            fit: line(lo, hi, |t| (fit.p_inf + fit.p_step * (-(t - fit.t0) / fit.tau_th).exp()) * 1e-3),
        });
    }

    // The estimator must accept the result as it would inside the FMU.
    estimator::Estimator::new(params).map_err(|e| format!("the calibration would be rejected by the estimator: {e}"))?;

    let experiments: Vec<String> = [
        ("displacement", o.displacement.is_some()),
        ("displacement-active", o.displacement_active.is_some()),
        ("force", o.force.is_some()),
        ("area", o.area.is_some()),
        ("thermal", o.thermal.is_some()),
        ("fingertip", o.fingertip.is_some()),
    ]
    .into_iter()
    .filter(|e| e.1)
    .map(|e| e.0.to_string())
    .collect();
    let origin = Provenance {
        date: Some(humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string()),
        experiments,
        tool: Some(format!("mechano {}", crate::VERSION)),
    };
    let text = calibration_toml(&params, &origin, &report.lines)?;
    for job in &plots {
        plot::draw(job)?;
    }
    std::fs::write(&o.out, text).map_err(|e| format!("{}: cannot be written: {e}", o.out.display()))?;
    for l in &report.lines {
        println!("{l}");
    }
    for job in &plots {
        println!("plot: {}", job.file.display());
    }
    println!("wrote {} (calibrated from {})", o.out.display(), origin.describe());
    Ok(())
}

/// One sealed chamber's displacement experiment (Fig. 11).
struct Chamber {
    /// Pressure column of the CSV file.
    column: &'static str,
    /// +1 for the passive chamber, compressed by y (V2 = A (S2 − y)); −1 for
    /// the active one, which y elongates (V1 = A (S1 + y)): Boyle then gives
    /// −y = S1 (P1 − P0,1)/P1, the same ρ method with the sign of y turned.
    sign: f64,
    what: &'static str,
    png: &'static str,
    title: &'static str,
    rho: &'static str,
}

const PASSIVE: Chamber = Chamber {
    column: "P2",
    sign: 1.0,
    what: "displacement (rho method)",
    png: "calibration_displacement.png",
    title: "Fig. 11: y = S rho, S",
    rho: "rho = (P2 - P0)/P2",
};

const ACTIVE: Chamber = Chamber {
    column: "P1",
    sign: -1.0,
    what: "active-chamber displacement",
    png: "calibration_displacement_active.png",
    title: "active chamber: y = -S1 rho, S1",
    rho: "rho = (P1 - P0,1)/P1",
};

/// Reads one chamber's (P, y) file and fits S and P0 by the ρ method.
fn fit_chamber(
    file: &Path,
    ch: &Chamber,
    p_atm: f64,
    plot_dir: &Path,
) -> Result<(calibration::BoyleFit<f64>, PlotJob), String> {
    let table = data::read(
        file,
        [(ch.column, Quantity::Pressure), ("y", Quantity::Length)],
        p_atm,
    )?;
    let signed: Vec<(f64, f64)> = table.rows.iter().map(|r| (r[0], ch.sign * r[1])).collect();
    let fit =
        calibration::fit_boyle(&signed).map_err(|e| sample_error(file, &table, &e.to_string()))?;
    check_quality(file, ch.what, &fit.quality)?;
    let points: Vec<(f64, f64)> = table.rows.iter().map(|r| ((r[0] - fit.p0) / r[0], r[1] * 1e3)).collect();
    let (lo, hi) = bounds(points.iter().map(|p| p.0));
    let plot = PlotJob {
        file: plot_dir.join(ch.png),
        title: format!(
            "{} = {:.3} mm, R = {:.4}",
            ch.title,
            fit.s * 1e3,
            fit.quality.r
        ),
        x_label: ch.rho.into(),
        y_label: "y [mm]".into(),
        points,
        fit: line(lo, hi, |r| ch.sign * fit.s * r * 1e3),
    };
    Ok((fit, plot))
}

/// The part of a step-response record from the pressure peak on: the rest
/// before the stroke and the fast stroke itself are not a relaxation and
/// would bias τ_th. A compression ends above where it started and peaks
/// above where it settles (an expansion the other way round), so the peak
/// is the extreme of P in the direction of the step.
fn relaxation(rows: &[(f64, f64)]) -> &[(f64, f64)] {
    let (Some(first), Some(last)) = (rows.first(), rows.last()) else {
        return rows;
    };
    let dir = if last.1 >= first.1 { 1.0 } else { -1.0 };
    let mut k = 0;
    for (i, r) in rows.iter().enumerate() {
        if dir * r.1 > dir * rows[k].1 {
            k = i;
        }
    }
    &rows[k..]
}

fn sample_error(file: &Path, table: &data::Table, msg: &str) -> String {
    // Point at the line when the estimator's message names a sample index.
    if let Some(pos) = msg.find("index ") {
        let digits: String = msg[pos + 6..]
            .chars()
            .take_while(|c| c.is_ascii_digit())
            .collect();
        if let Some(line) = digits
            .parse::<usize>()
            .ok()
            .and_then(|i| table.lines.get(i))
        {
            return format!("{}: line {line}: {msg}", file.display());
        }
    }
    format!("{}: {msg}", file.display())
}

fn bounds(xs: impl Iterator<Item = f64>) -> (f64, f64) {
    xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
        (lo.min(x), hi.max(x))
    })
}

fn line(lo: f64, hi: f64, f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    if !(lo.is_finite() && hi.is_finite()) {
        return Vec::new();
    }
    (0..=200)
        .map(|i| lo + (hi - lo) * i as f64 / 200.0)
        .map(|x| (x, f(x)))
        .collect()
}

fn calibration_toml(params: &Params<f64>, origin: &Provenance, report: &[String]) -> Result<String, String> {
    let mut comment = vec!["Calibration for Mechanoreception.fmu, written by `mechano calibrate`.".to_string()];
    comment.extend(report.iter().cloned());
    let text = mechanoreception::calibration_file::to_toml(params, origin, &comment);
    // Read it back with the FMU's own parser: what we write, the FMU accepts.
    let mut back = Params::<f64>::default();
    mechanoreception::calibration_file::parse(&text, &mut back)
        .map_err(|e| format!("the FMU would refuse this calibration: {e}"))?;
    Ok(text)
}
