//! Checkpoints of `critvel fem`: the whole evolving state of a run at a step boundary, in
//! `checkpoint.bin` of the run's folder, from which `critvel fem CASE --resume DIR` continues
//! the run to the result an uninterrupted run gives, bit for bit (docs/fem.md, "Interrupt,
//! checkpoint and resume").
//!
//! The file: the magic line `critvel fem checkpoint`, the format version, the case's
//! fingerprint, the checksum of the state (a 64-bit FNV-1a hash of its bytes: any altered byte
//! changes it, since each step of the hash is a bijection of the running value), then the state ([`critvel_core::methods::fem::state`], every f64 as its raw
//! bits): the model's (soil and rail), the passage's (steps taken, receivers' histories,
//! envelope, peaks, work, quarter cars, contact extrema), the soil recorder's and the
//! snapshots' (the files written so far, which a resumed run copies). It is written into a
//! temporary file renamed over the previous one, so a run killed while writing leaves the
//! previous checkpoint whole.
//!
//! The fingerprint is a 64-bit FNV-1a hash of critvel's version and of the validated run
//! (every value the model, the passage and the outputs are built from, exactly), so a resume
//! with another case, or by another critvel, is refused rather than mixed; the run control
//! keys (`checkpoint_minutes`) are not part of it.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{anyhow, bail, Context, Result};
use critvel_core::methods::fem::passage::PassageRun;
use critvel_core::methods::fem::soil_record::SoilRecorder;
use critvel_core::methods::fem::state::{StateReader, StateWriter};
use critvel_core::methods::fem::track_model::TrackModel;

use super::snapshots::Snapshots;
use critvel_case::fem::FemCase;
use critvel_core::progress::Watch;

/// The checkpoint's file name in a run's folder.
pub(super) const FILE: &str = "checkpoint.bin";
const MAGIC: &[u8] = b"critvel fem checkpoint\n";
/// Raised whenever the layout of the file changes (3: the state's checksum).
const VERSION: u64 = 3;
/// The header after the magic line: version, fingerprint, checksum (bytes).
const HEADER: usize = 24;
/// The testing aid: stop as if interrupted after this soil step (docs/fem.md).
const STOP_AFTER_STEP: &str = "CRITVEL_STOP_AFTER_STEP";

/// The 64-bit FNV-1a hash of `bytes`.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The fingerprint of `fem`'s run (see the module's documentation).
fn fingerprint(fem: &FemCase) -> u64 {
    fnv1a(format!("critvel {} {:?}", env!("CARGO_PKG_VERSION"), fem.run).as_bytes())
}

/// Writes the checkpoint of a run of `fem` into `dir`: its size (bytes).
pub(super) fn write(
    dir: &Path,
    fem: &FemCase,
    model: &TrackModel,
    pass: &PassageRun,
    recorder: &SoilRecorder,
    snaps: &mut Snapshots,
) -> Result<usize> {
    let mut w = StateWriter::new();
    model.track.save_state(&mut w);
    pass.save_state(&mut w);
    recorder.save_state(&mut w);
    snaps.save_state(&mut w);
    let state = w.into_bytes();
    let mut header = StateWriter::new();
    header.u64(VERSION);
    header.u64(fingerprint(fem));
    header.u64(fnv1a(&state));
    let mut bytes = MAGIC.to_vec();
    bytes.extend(header.into_bytes());
    bytes.extend(state);
    let (tmp, path) = (dir.join(format!("{FILE}.tmp")), dir.join(FILE));
    std::fs::write(&tmp, &bytes)
        .and_then(|()| std::fs::rename(&tmp, &path))
        .with_context(|| format!("cannot write the checkpoint {}", path.display()))?;
    Ok(bytes.len())
}

/// Removes the checkpoint of a run that reached its end (nothing is left to resume).
pub(super) fn remove(dir: &Path) -> Result<()> {
    let path = dir.join(FILE);
    match std::fs::remove_file(&path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(anyhow!("cannot remove {}: {e}", path.display()))
        }
        _ => Ok(()),
    }
}

/// A checkpoint read for a resume, its header checked against the case.
pub(super) struct Saved {
    /// The folder it was read from (the earlier snapshots are copied from there).
    dir: PathBuf,
    path: PathBuf,
    /// The state after the header.
    state: Vec<u8>,
}

impl Saved {
    /// Reads `dir`'s checkpoint for a run of `fem`: an error if it is missing, is not a
    /// checkpoint, was written for another case or by another critvel, or its state does not
    /// match its checksum (altered or damaged after it was written).
    pub(super) fn read(dir: &Path, fem: &FemCase) -> Result<Self> {
        let path = dir.join(FILE);
        let bytes = std::fs::read(&path).map_err(|e| {
            anyhow!(
                "--resume {}: cannot read its checkpoint {}: {e} (a run writes it when interrupted by Ctrl-C, and every [fem] checkpoint_minutes)",
                dir.display(),
                path.display()
            )
        })?;
        let Some(rest) = bytes.strip_prefix(MAGIC) else {
            bail!(
                "--resume: {} is not a critvel fem checkpoint",
                path.display()
            );
        };
        let mut r = StateReader::new(rest);
        let corrupt = |e| {
            anyhow!(
                "--resume: the checkpoint {} is corrupt: {e}",
                path.display()
            )
        };
        let version = r.u64("the header").map_err(corrupt)?;
        if version != VERSION {
            bail!(
                "--resume: the checkpoint {} has format version {version}, this critvel reads version {VERSION}",
                path.display()
            );
        }
        if r.u64("the header").map_err(corrupt)? != fingerprint(fem) {
            bail!(
                "--resume: the checkpoint {} was written for another case (or by another version of critvel): resume with the case file of the interrupted run, unchanged",
                path.display()
            );
        }
        let checksum = r.u64("the header").map_err(corrupt)?;
        let state = rest[HEADER..].to_vec();
        if fnv1a(&state) != checksum {
            bail!(
                "--resume: the checkpoint {} is corrupt: its contents do not match the checksum written with them (the file was altered or damaged after it was written); run the case again without --resume",
                path.display()
            );
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            path,
            state,
        })
    }

    /// Restores the state into a run built afresh from the same case, and copies the earlier
    /// snapshots into its folder.
    pub(super) fn restore(
        &self,
        model: &mut TrackModel,
        pass: &mut PassageRun,
        recorder: &mut SoilRecorder,
        snaps: &mut Snapshots,
    ) -> Result<()> {
        let corrupt = |e| {
            anyhow!(
                "--resume: the checkpoint {} is corrupt: {e}",
                self.path.display()
            )
        };
        let mut r = StateReader::new(&self.state);
        model.track.load_state(&mut r).map_err(corrupt)?;
        pass.load_state(&mut r).map_err(corrupt)?;
        recorder.load_state(&mut r).map_err(corrupt)?;
        snaps.load_state(&mut r, &self.dir)?;
        r.finish().map_err(corrupt)
    }
}

/// When a run writes a checkpoint and when it stops.
pub(super) struct Control {
    /// Whether checkpoints are written (a run that can be resumed: one speed, linear soil).
    enabled: bool,
    /// Seconds of stepping between checkpoints, and the last one (or the start).
    every: f64,
    last: Instant,
    /// [`STOP_AFTER_STEP`], when set.
    stop_after: Option<u64>,
}

impl Control {
    pub(super) fn new(fem: &FemCase, enabled: bool) -> Result<Self> {
        let stop_after = match std::env::var(STOP_AFTER_STEP) {
            Err(_) => None,
            Ok(v) => Some(
                v.parse()
                    .map_err(|_| anyhow!("{STOP_AFTER_STEP} = {v:?}: give a soil step (>= 1)"))?,
            ),
        };
        Ok(Self {
            enabled,
            every: fem.checkpoint_every,
            last: Instant::now(),
            stop_after,
        })
    }

    /// Whether checkpoints are written.
    pub(super) fn enabled(&self) -> bool {
        self.enabled
    }

    /// Why the run stops after soil step `step`, if it does: Ctrl-C or SIGTERM, or the
    /// testing aid.
    pub(super) fn stop(&self, step: u64, watch: &dyn Watch) -> Option<&'static str> {
        if watch.stop_requested() {
            Some("interrupted by Ctrl-C or SIGTERM")
        } else if self.stop_after == Some(step) {
            Some("stopped by CRITVEL_STOP_AFTER_STEP")
        } else {
            None
        }
    }

    /// Whether a periodic checkpoint is due now (the clock restarts when it is).
    pub(super) fn checkpoint_due(&mut self) -> bool {
        let due = self.enabled && self.last.elapsed().as_secs_f64() >= self.every;
        if due {
            self.last = Instant::now();
        }
        due
    }
}
