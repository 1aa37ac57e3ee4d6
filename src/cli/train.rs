//! `redress train tid`: train a learned scratch policy on recorded demonstrations: ACT
//! (the default) or the ridge baseline.

use std::path::PathBuf;
use std::time::Instant;

use skills::detach::scratch::Episode;
use skills_act::{ActConfig, Progress, TrainSettings};

use crate::cli::batch::progress_bar;
use crate::cli::error::CliError;
use crate::cli::io::{Exit, Io};
use crate::demos::file::read_episodes;
use crate::demos::train::{act_batches, train_act, train_ridge};

/// Arguments of `redress train`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Train,
}

#[derive(Debug, clap::Subcommand)]
enum Train {
    /// A tape-initial-detachment policy (ff_act / nf_act, or the ridge baseline
    /// ff_ridge / nf_ridge) from `redress demos record` files.
    Tid(TidArgs),
}

/// Which model to train.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum ModelArg {
    /// ACT: transformer encoder–decoder over masks, force and tip, trained as a CVAE.
    Act,
    /// Ridge regression from hand-made features to the chunk (the baseline).
    Ridge,
}

/// Arguments of `redress train tid`.
#[derive(Debug, clap::Args)]
struct TidArgs {
    /// The model.
    #[arg(long, value_enum, default_value_t = ModelArg::Act)]
    model: ModelArg,
    /// Demonstration files (MCAP), comma-separated.
    #[arg(long, value_delimiter = ',', value_name = "FILE,..", required = true)]
    demos: Vec<PathBuf>,
    /// Actions per predicted chunk, k.
    #[arg(long, value_name = "K", default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=200))]
    chunk: u64,
    /// Ridge only: the weight λ of the fit. The default shrinks hard: the policy meets
    /// surfaces it was not shown (skin after phantom demonstrations), and a weakly
    /// regularised fit extrapolates there.
    #[arg(long, value_name = "λ", default_value_t = 0.1)]
    ridge: f64,
    /// ACT only: passes over the training data.
    #[arg(long, value_name = "N", default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=10_000))]
    epochs: u64,
    /// ACT only: samples per mini-batch.
    #[arg(long, value_name = "N", default_value_t = 128, value_parser = clap::value_parser!(u64).range(1..=65_536))]
    batch: u64,
    /// ACT only: AdamW's learning rate.
    #[arg(long, value_name = "LR", default_value_t = 2e-3)]
    lr: f64,
    /// ACT only: weight β of the KL term (the ACT paper's 10).
    #[arg(long, value_name = "Β", default_value_t = 10.0)]
    kl_weight: f64,
    /// ACT only: seed of the initial weights and the batch order.
    #[arg(long, value_name = "S", default_value_t = 0)]
    seed: u64,
    /// The model file to write (safetensors).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Do not show the progress bar.
    #[arg(long, short)]
    quiet: bool,
}

impl TidArgs {
    /// The command that makes this model, as recorded in its file.
    fn command(&self) -> String {
        let demos = self
            .demos
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(",");
        let specific = match self.model {
            ModelArg::Ridge => format!("--ridge {}", self.ridge),
            ModelArg::Act => format!(
                "--epochs {} --batch {} --lr {} --kl-weight {} --seed {}",
                self.epochs, self.batch, self.lr, self.kl_weight, self.seed
            ),
        };
        format!(
            "redress train tid --model {} --demos {demos} --chunk {} {specific} --out {}",
            match self.model {
                ModelArg::Act => "act",
                ModelArg::Ridge => "ridge",
            },
            self.chunk,
            self.out.display()
        )
    }
}

pub(super) fn run(args: &Args, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let Train::Tid(a) = &args.command;
    let start = Instant::now();
    let mut episodes: Vec<Episode> = Vec::new();
    let mut sources = Vec::new();
    for path in &a.demos {
        match read_episodes(path) {
            Ok((e, meta)) => {
                sources.push(format!(
                    "{} ({})",
                    path.display(),
                    meta.get("command")
                        .map_or("unknown command", String::as_str)
                ));
                episodes.extend(e);
            }
            Err(e) => {
                writeln!(io.err, "error: {e}")?;
                return Ok(Exit::Invalid);
            }
        }
    }
    let read = start.elapsed();
    if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty())
        && let Err(e) = std::fs::create_dir_all(dir)
    {
        writeln!(io.err, "error: cannot create {}: {e}", dir.display())?;
        return Ok(Exit::Invalid);
    }
    let saved = match a.model {
        ModelArg::Ridge => ridge(a, io, &episodes, &sources, read)?,
        ModelArg::Act => act(a, io, &episodes, &sources)?,
    };
    if saved != Exit::Success {
        return Ok(saved);
    }
    writeln!(
        io.out,
        "wall time {:.1} s (reading {:.1} s): {}",
        start.elapsed().as_secs_f64(),
        read.as_secs_f64(),
        a.out.display()
    )?;
    Ok(Exit::Success)
}

fn ridge(
    a: &TidArgs,
    io: &mut Io<'_>,
    episodes: &[Episode],
    sources: &[String],
    read: std::time::Duration,
) -> Result<Exit, CliError> {
    let fit_start = Instant::now();
    let (mut model, report) = match train_ridge(episodes, a.chunk as usize, a.ridge) {
        Ok(m) => m,
        Err(e) => {
            writeln!(io.err, "error: {e}")?;
            return Ok(Exit::Invalid);
        }
    };
    let fit = fit_start.elapsed();
    model.set_metadata("demos", &sources.join("; "));
    model.set_metadata("command", &a.command());
    if let Err(e) = model.save(&a.out) {
        writeln!(io.err, "error: {e}")?;
        return Ok(Exit::Invalid);
    }
    writeln!(
        io.out,
        "ridge: {} episodes (the last tenth held out), {} training pairs: first-action RMSE \
         {:.3} mm (training), {:.3} mm (held out); read {:.2} s, fit {:.3} s",
        episodes.len(),
        report.samples,
        report.train_rmse_mm,
        report.held_out_rmse_mm,
        read.as_secs_f64(),
        fit.as_secs_f64(),
    )?;
    Ok(Exit::Success)
}

fn act(
    a: &TidArgs,
    io: &mut Io<'_>,
    episodes: &[Episode],
    sources: &[String],
) -> Result<Exit, CliError> {
    if !(a.lr.is_finite() && a.lr > 0.0) {
        writeln!(io.err, "error: --lr must be above 0, got {}", a.lr)?;
        return Ok(Exit::Invalid);
    }
    let settings = TrainSettings {
        config: ActConfig {
            kl_weight: a.kl_weight,
            ..ActConfig::standard(a.chunk as usize)
        },
        epochs: a.epochs as usize,
        batch: a.batch as usize,
        lr: a.lr,
        seed: a.seed,
        ..TrainSettings::standard(a.chunk as usize)
    };
    if episodes.is_empty() {
        writeln!(io.err, "error: cannot train: no demonstrations")?;
        return Ok(Exit::Invalid);
    }
    let per_epoch = act_batches(episodes, settings.batch);
    let bar = progress_bar((per_epoch * settings.epochs) as u64, a.quiet, "batches");
    let mut lines = Vec::new();
    let started = Instant::now();
    let trained = train_act(episodes, &settings, |p| match p {
        Progress::Batch => bar.inc(1),
        Progress::Epoch(r) => {
            let line = format!(
                "epoch {:>3}: train loss {:.4} (L1 {:.4}, KL {:.4}), held-out L1 {:.4}, \
                 first-action RMSE {:.3} mm",
                r.epoch, r.train_loss, r.train_l1, r.train_kl, r.held_l1, r.held_rmse_mm
            );
            bar.println(&line);
            lines.push(line);
        }
    });
    bar.finish_and_clear();
    let (mut model, reports) = match trained {
        Ok(m) => m,
        Err(e) => {
            writeln!(io.err, "error: {e}")?;
            return Ok(Exit::Invalid);
        }
    };
    let train_s = started.elapsed().as_secs_f64();
    // A hidden bar prints nothing: the epochs go to stdout either way.
    if bar.is_hidden() {
        for l in &lines {
            writeln!(io.out, "{l}")?;
        }
    }
    let last = reports.last();
    model.set_provenance("demos", &sources.join("; "));
    model.set_provenance("command", &a.command());
    model.set_provenance("episodes", &episodes.len().to_string());
    model.set_provenance("epochs", &settings.epochs.to_string());
    if let Some(r) = last {
        model.set_provenance("train_loss", &format!("{:.5}", r.train_loss));
        model.set_provenance("held_out_l1", &format!("{:.5}", r.held_l1));
        model.set_provenance("held_out_rmse_mm", &format!("{:.4}", r.held_rmse_mm));
    }
    model.set_provenance("train_wall_s", &format!("{train_s:.1}"));
    if let Err(e) = model.save(&a.out) {
        writeln!(io.err, "error: {e}")?;
        return Ok(Exit::Invalid);
    }
    writeln!(
        io.out,
        "act: {} episodes (the last tenth held out), {} epochs of {per_epoch} batches in \
         {train_s:.1} s; final train loss {:.4}, held-out L1 {:.4}, first-action RMSE {:.3} mm",
        episodes.len(),
        settings.epochs,
        last.map_or(f64::NAN, |r| r.train_loss),
        last.map_or(f64::NAN, |r| r.held_l1),
        last.map_or(f64::NAN, |r| r.held_rmse_mm),
    )?;
    Ok(Exit::Success)
}
