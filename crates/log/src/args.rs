//! The standard Rerun flags (`--spawn`, `--save FILE.rrd`, `--connect [URL]`, `--stdout`) for every
//! command that runs something, with "no flag = no logging".
//!
//! `rerun::clap::RerunArgs` defaults to spawning a viewer; this wrapper adds the same flags but
//! remembers whether the user gave any of them, so a plain `vfm sim` logs nothing and pays nothing.

use clap::parser::ValueSource;
use clap::{ArgMatches, Args, Command, FromArgMatches};

/// Flatten into a command's arguments: `#[command(flatten)] pub rerun: RerunFlags`.
#[derive(Debug, Clone)]
pub struct RerunFlags {
    args: rerun::clap::RerunArgs,
    requested: bool,
    stdout: bool,
    /// `--save FILE.rrd`, where given.
    save: Option<std::path::PathBuf>,
    /// `--connect [URL]`, where given (`Some(None)`: the default URL).
    connect: Option<Option<String>>,
}

/// Where `--connect` with no URL sends the recording (Rerun's default).
pub const DEFAULT_CONNECT_URL: &str = "rerun+http://127.0.0.1:9876/proxy";

/// The argument ids `rerun::clap::RerunArgs` defines that turn logging on.
const SINK_FLAGS: [&str; 4] = ["spawn", "save", "connect", "stdout"];

impl RerunFlags {
    /// True when the user asked for a recording (any of the sink flags).
    pub fn requested(&self) -> bool {
        self.requested
    }

    /// True with `--stdout`: the recording is written to stdout, so the command must print nothing
    /// else there.
    pub fn to_stdout(&self) -> bool {
        self.stdout
    }

    /// The file `--save` writes, where given.
    pub fn save_path(&self) -> Option<&std::path::Path> {
        self.save.as_deref()
    }

    /// The viewer `--connect` sends to, where given.
    pub fn connect_url(&self) -> Option<&str> {
        self.connect
            .as_ref()
            .map(|url| url.as_deref().unwrap_or(DEFAULT_CONNECT_URL))
    }

    /// The flags for one part of a command that makes a recording per part (a sweep's point, a
    /// strategy, a run): `--save X.rrd` becomes `X-<label>.rrd`; `--spawn` and `--connect` send
    /// every part to the same viewer. `None` without a Rerun flag.
    pub fn part(&self, label: &str) -> Result<Option<Self>, super::LogError> {
        if !self.requested {
            return Ok(None);
        }
        if self.stdout {
            return Err(super::LogError::InvalidSetting(
                "--stdout carries one recording, and this command makes one per part: use --save FILE.rrd"
                    .into(),
            ));
        }
        let label: String = label
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' || c == '.' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        let args: Vec<std::ffi::OsString> = if let Some(save) = &self.save {
            let stem = save
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            let file = save.with_file_name(format!("{stem}-{label}.rrd"));
            vec!["--save".into(), file.into_os_string()]
        } else if let Some(url) = &self.connect {
            match url {
                Some(url) => vec!["--connect".into(), url.into()],
                None => vec!["--connect".into()],
            }
        } else {
            vec!["--spawn".into()]
        };
        Self::parse_from(args)
            .map(Some)
            .map_err(|e| super::LogError::InvalidSetting(e.to_string()))
    }

    /// The wrapped Rerun arguments (used only when [`Self::requested`]).
    pub fn rerun_args(&self) -> &rerun::clap::RerunArgs {
        &self.args
    }

    /// Flags as if parsed from `args` (e.g. `["--save", "x.rrd"]`): for tests and programs without
    /// a CLI.
    pub fn parse_from<I, T>(args: I) -> Result<Self, clap::Error>
    where
        I: IntoIterator<Item = T>,
        T: Into<std::ffi::OsString> + Clone,
    {
        let command = Self::augment_args(Command::new("vfm"));
        let matches = command.try_get_matches_from(
            std::iter::once("vfm".into()).chain(args.into_iter().map(Into::into)),
        )?;
        Self::from_arg_matches(&matches)
    }
}

impl FromArgMatches for RerunFlags {
    fn from_arg_matches(matches: &ArgMatches) -> Result<Self, clap::Error> {
        let args = rerun::clap::RerunArgs::from_arg_matches(matches)?;
        let requested = SINK_FLAGS.iter().any(|id| {
            matches!(
                matches.value_source(id),
                Some(ValueSource::CommandLine | ValueSource::EnvVariable)
            )
        });
        let stdout = matches
            .try_get_one::<bool>("stdout")
            .ok()
            .flatten()
            .copied()
            .unwrap_or(false);
        let save = matches
            .try_get_one::<std::path::PathBuf>("save")
            .ok()
            .flatten()
            .cloned();
        // `--connect` with or without a URL (the value is optional).
        let connect = matches!(
            matches.value_source("connect"),
            Some(ValueSource::CommandLine | ValueSource::EnvVariable)
        )
        .then(|| {
            matches
                .try_get_one::<String>("connect")
                .ok()
                .flatten()
                .cloned()
        });
        Ok(Self {
            args,
            requested,
            stdout,
            save,
            connect,
        })
    }

    fn update_from_arg_matches(&mut self, matches: &ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(matches)?;
        Ok(())
    }
}

impl Args for RerunFlags {
    fn augment_args(command: Command) -> Command {
        keep_command_texts(command, rerun::clap::RerunArgs::augment_args)
    }

    fn augment_args_for_update(command: Command) -> Command {
        keep_command_texts(command, rerun::clap::RerunArgs::augment_args_for_update)
    }
}

/// `RerunArgs` carries `#[clap(author, version, about)]`, which would replace the host command's
/// help texts with Rerun's: keep the host's about texts, and its lack of a version or author
/// (subcommands have none).
fn keep_command_texts(command: Command, augment: fn(Command) -> Command) -> Command {
    let about = command.get_about().cloned();
    let long_about = command.get_long_about().cloned();
    let had_version = command.get_version().is_some();
    let had_author = command.get_author().is_some();
    let mut command = augment(command);
    command = match about {
        Some(text) => command.about(text),
        None => command.about(None::<&'static str>),
    };
    command = match long_about {
        Some(text) => command.long_about(text),
        None => command.long_about(None::<&'static str>),
    };
    if !had_version {
        command = command.version(None::<&'static str>);
    }
    if !had_author {
        command = command.author(None::<&'static str>);
    }
    command
}
