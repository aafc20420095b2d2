//! `trajopt init ROBOT [--ee NAME] [-o FILE] [--force] [--name NAME]`: a commented starting
//! problem for a robot (`trajopt::problem::template`), checked by resolving it as `solve` would
//! before anything is written; on stdout without `-o`. An existing FILE is an error unless
//! `--force`.

use std::path::{Component, Path, PathBuf};

use trajopt::problem::{self, TemplateInput};

use super::print::{note, print};
use super::{CliError, Outcome};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Robot model file (MJCF .xml or URDF .urdf).
    robot: PathBuf,
    /// End-effector body, link or site (default: the model's unique leaf body).
    #[arg(long)]
    ee: Option<String>,
    /// Write the problem to FILE (default: stdout, with the model path relative to the current
    /// directory).
    #[arg(short, long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Overwrite FILE if it exists.
    #[arg(long, requires = "out")]
    force: bool,
    /// The problem's name (default: FILE's stem, or `<robot>_example`).
    #[arg(long)]
    name: Option<String>,
}

pub fn run(args: &Args) -> Result<Outcome, CliError> {
    let (model, physics) = trajopt::model::load_with_physics(&args.robot)?;
    let chain = trajopt::kinematics::Chain::from_model(&model, args.ee.as_deref())?;
    if let Some(out) = &args.out
        && out.exists()
        && !args.force
    {
        return Err(CliError::argument(
            format!(
                "{} exists; trajopt init does not overwrite it",
                out.display()
            ),
            "pass --force to replace it, or choose another -o FILE",
        ));
    }
    // Where the problem file will be: relative model paths start from its folder.
    let problem_file = match &args.out {
        Some(out) => absolute(out)?,
        None => absolute(Path::new("problem.toml"))?,
    };
    let folder = problem_file.parent().unwrap_or(Path::new("/"));
    if let Some(out) = &args.out
        && !folder.is_dir()
    {
        let given = out.parent().filter(|p| !p.as_os_str().is_empty());
        return Err(CliError::argument(
            format!(
                "cannot write {}: the folder {} does not exist",
                out.display(),
                given.unwrap_or(folder).display()
            ),
            "create the folder first, or choose another -o FILE",
        ));
    }
    let robot = absolute(&args.robot)?;
    let model_path = relative(folder, &robot)
        .unwrap_or(robot.clone())
        .to_string_lossy()
        .replace('\\', "/");
    let name = args.name.clone().unwrap_or_else(|| match &args.out {
        Some(out) => super::solve::stem(out),
        None => format!("{}_example", model.name),
    });
    let text = problem::template(&TemplateInput {
        model: &model,
        physics: &physics,
        chain: &chain,
        model_path: &model_path,
        name: &name,
    });
    // The template is meant to be valid as written: a file it cannot resolve is trajopt's bug,
    // reported as such rather than written.
    let bug = |e: problem::ProblemError| {
        CliError::argument(
            format!(
                "the problem written for {} does not resolve: {e}",
                args.robot.display()
            ),
            "this is a bug in trajopt init; please report it with the model file",
        )
    };
    let parsed = problem::parse(&problem_file, &text).map_err(bug)?;
    problem::resolve(&parsed, &model).map_err(bug)?;
    match &args.out {
        Some(out) => {
            std::fs::write(out, &text)
                .map_err(|e| CliError::io(format!("cannot write {}", out.display()), e))?;
            note(format_args!(
                "wrote {}: solve it with `trajopt solve {}`",
                out.display(),
                out.display()
            ));
        }
        None => print(&text)?,
    }
    Ok(Outcome::Success)
}

/// `path` from the root, `.` and `..` resolved lexically (through the current directory for a
/// relative path).
fn absolute(path: &Path) -> Result<PathBuf, CliError> {
    let joined = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir()
            .map_err(|e| CliError::io("cannot read the current directory", e))?
            .join(path)
    };
    let mut out = PathBuf::new();
    for c in joined.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    Ok(out)
}

/// `to` relative to the folder `from` (both absolute and lexically clean); `None` when they share
/// no more than the root (`/tmp` and `/work`: the absolute path reads better).
fn relative(from: &Path, to: &Path) -> Option<PathBuf> {
    let (a, b): (Vec<_>, Vec<_>) = (from.components().collect(), to.components().collect());
    let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    if !a[..common]
        .iter()
        .any(|c| matches!(c, Component::Normal(_)))
    {
        return None;
    }
    let mut out = PathBuf::new();
    for _ in common..a.len() {
        out.push("..");
    }
    for c in &b[common..] {
        out.push(c);
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths_climb_to_the_common_folder() {
        let rel = |a: &str, b: &str| relative(Path::new(a), Path::new(b));
        assert_eq!(
            rel("/w/problems", "/w/robots/fr3v2.xml"),
            Some(PathBuf::from("../robots/fr3v2.xml"))
        );
        assert_eq!(rel("/w", "/w/r.xml"), Some(PathBuf::from("r.xml")));
        assert_eq!(
            rel("/a/b/c", "/a/x.urdf"),
            Some(PathBuf::from("../../x.urdf"))
        );
        assert_eq!(rel("/tmp/x", "/work/r.xml"), None);
    }
}
