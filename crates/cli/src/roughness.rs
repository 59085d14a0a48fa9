//! `--roughness FILE.csv`: a measured roughness spectrum (EN 15610 style rows `wavelength [m],
//! level [dB re 1 µm]`) as the plain-line roughness of every scenario read, read once with the
//! library's reader; its findings (implausible levels, wavelengths in mm) go to stderr as notes.

use crossvib::scenario::{uploads, Roughness, Scenario};
use std::sync::OnceLock;

/// The file of `--roughness`, set once in `main`.
pub static FILE: OnceLock<Option<String>> = OnceLock::new();

/// The spectrum read from it (or the refusal, `--roughness FILE: excitation.roughness: reason`).
static READ: OnceLock<Result<Roughness, String>> = OnceLock::new();

fn read(file: &str) -> Result<Roughness, String> {
    let text = std::fs::read_to_string(file).map_err(|e| format!("--roughness {file}: cannot read: {e}"))?;
    let r = uploads::read_roughness_csv(&text).map_err(|e| format!("--roughness {file}: {e}"))?;
    if let Some(d) = uploads::describe_roughness(&r) {
        eprintln!("note: --roughness {file}: {d}");
    }
    uploads::check_roughness(&r).iter().for_each(|f| eprintln!("note: --roughness {file}: {}", f.message));
    Ok(r)
}

/// `s` with the measured spectrum as its `excitation.roughness` (the scenario's own
/// long-wavelength part kept where it has one), or as it is without `--roughness`.
pub fn apply(mut s: Scenario) -> Result<Scenario, String> {
    let Some(Some(file)) = FILE.get() else { return Ok(s) };
    let mut r = READ.get_or_init(|| read(file)).clone()?;
    if let (Roughness::Measured { long_wavelength, .. }, Some(Roughness::Iso3095Limit { long_wavelength: own, .. } | Roughness::Measured { long_wavelength: own, .. })) =
        (&mut r, &s.excitation.roughness)
    {
        *long_wavelength = *own;
    }
    s.excitation.roughness = Some(r);
    Ok(s)
}
