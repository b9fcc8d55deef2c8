//! `peristome tune`: serve the live tuner (`peristome::tune`) on 127.0.0.1, print its URL
//! (with the session's token) as the first line, open it in the browser unless `--no-browser`,
//! and serve until Ctrl-C.

use std::io::Write as _;
use std::path::PathBuf;

use peristome::tune::guard::new_token;
use peristome::tune::save::SaveTarget;
use peristome::tune::{bind, serve, Session};

use super::options::ConfigArg;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub config: ConfigArg,
    /// Port on 127.0.0.1 (0: a free one).
    #[arg(long, default_value_t = 0)]
    pub port: u16,
    /// Only print the URL; do not open a browser.
    #[arg(long)]
    pub no_browser: bool,
    /// Save to this file instead of the config file (the only way to save an embedded
    /// preset; without it a preset can only be downloaded).
    #[arg(long, value_name = "PATH")]
    pub save: Option<PathBuf>,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = args.config.load()?;
    // A config read from a file saves back to it; an embedded preset only with --save.
    let from_file = args.config.config.as_ref().filter(|p| p.is_file()).cloned();
    let save = args.save.clone().or(from_file).map(SaveTarget::new);
    let session = Session {
        file: loaded.file.clone(),
        text: loaded.text.clone(),
        save,
    };
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    runtime.block_on(async {
        let listener = bind(args.port).await?;
        let token = new_token()?;
        let url = format!("http://{}/?token={token}", listener.local_addr()?);
        println!("{url}");
        std::io::stdout().flush()?;
        eprintln!(
            "tuning {} (saves to {}); Ctrl-C stops the server",
            session.file,
            session
                .save
                .as_ref()
                .map_or("nowhere: download only".to_string(), |t| t
                    .path
                    .display()
                    .to_string())
        );
        if !args.no_browser {
            match webbrowser::open(&url) {
                Ok(()) => eprintln!("opened the URL above in a browser"),
                Err(e) => eprintln!("could not open a browser ({e}); open the URL above yourself"),
            }
        }
        super::input::serving();
        serve(listener, session, token, async {
            while !super::input::interrupted() {
                tokio::time::sleep(std::time::Duration::from_millis(200)).await;
            }
        })
        .await
    })
}
