//! `pancoat config`: print the default study config, or check a config file.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;

use pancoat::config::StudyOverrides;
use pancoat::study::Study;

/// Arguments of `pancoat config`.
#[derive(Debug, Args)]
pub struct ConfigArgs {
    /// Print the built-in default config (the study's set-up) as TOML.
    #[arg(long)]
    print_default: bool,
    /// Check this config file and print it with every default filled in.
    #[arg(long, value_name = "FILE", conflicts_with = "print_default")]
    check: Option<PathBuf>,
}

/// Runs `pancoat config`.
pub fn run(args: ConfigArgs) -> anyhow::Result<()> {
    if args.check.is_none() && !args.print_default {
        anyhow::bail!("say --print-default or --check FILE");
    }
    let study = Study::load(args.check.as_deref(), &StudyOverrides::default())?;
    let config = study.resolved_config();
    let text = toml::to_string_pretty(&config).context("writing the config as TOML")?;
    println!("# pancoat study config (keys: docs/config.md)\n{text}");
    if let Some(path) = &args.check {
        eprintln!("{}: valid", path.display());
    }
    Ok(())
}
