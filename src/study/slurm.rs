//! `swirl sweep --slurm`: a Slurm job array whose task K runs shard K of the sweep into the
//! same folder (a shared file system); `swirl merge DIR` then joins the shards.

use crate::io::atomic::write_atomic;
use std::fs;
use std::path::{Path, PathBuf};

/// The array's resources.
#[derive(Debug, Clone, PartialEq)]
pub struct JobArray {
    pub tasks: u64,
    /// CPUs per task (each runs that many points at once).
    pub cpus: u16,
    /// `--time` of each task, as sbatch reads it.
    pub time: Option<String>,
    /// Extra `#SBATCH` lines.
    pub options: Vec<String>,
}

/// A shell word, quoted when it needs to be.
pub fn shell_word(word: &str) -> String {
    if !word.is_empty()
        && word
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-=,:+".contains(c))
    {
        word.to_owned()
    } else {
        format!("'{}'", word.replace('\'', r"'\''"))
    }
}

/// The job-array script: `command` (the sweep command's words, absolute paths) run by
/// every task with `--shard TASK/TASKS --jobs CPUS`, logs in `out`/slurm.
pub fn job_array_script(exe: &Path, out: &Path, command: &[String], job: &JobArray) -> String {
    let tasks = job.tasks;
    let command: Vec<String> = command.iter().map(|w| shell_word(w)).collect();
    let logs = out.join("slurm");
    let mut script = format!(
        "#!/bin/bash\n\
         # Written by `swirl sweep --slurm`: {tasks} array tasks, task K runs shard K/{tasks}\n\
         # of the sweep into {out} (which every node must see). When all are done:\n\
         #   {exe} merge {out}\n\
         #SBATCH --job-name=swirl-sweep\n\
         #SBATCH --array=1-{tasks}\n\
         #SBATCH --cpus-per-task={cpus}\n\
         #SBATCH --output={logs}/task-%a.log\n",
        out = out.display(),
        exe = exe.display(),
        cpus = job.cpus,
        logs = logs.display(),
    );
    if let Some(t) = &job.time {
        script.push_str(&format!("#SBATCH --time={t}\n"));
    }
    for o in &job.options {
        script.push_str(&format!("#SBATCH {o}\n"));
    }
    script.push_str(&format!(
        "set -euo pipefail\n\
         exec {} --shard \"${{SLURM_ARRAY_TASK_ID}}/{tasks}\" --jobs \"${{SLURM_CPUS_PER_TASK:-1}}\"\n",
        command.join(" ")
    ));
    script
}

/// Write `out`/sweep.sbatch (and the log folder); returns the script's path.
pub fn write_job_array(
    exe: &Path,
    out: &Path,
    command: &[String],
    job: &JobArray,
) -> Result<PathBuf, String> {
    let logs = out.join("slurm");
    fs::create_dir_all(&logs).map_err(|e| format!("{}: {e}", logs.display()))?;
    let path = out.join("sweep.sbatch");
    write_atomic(&path, job_array_script(exe, out, command, job).as_bytes())
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_are_quoted_only_when_the_shell_needs_it() {
        assert_eq!(shell_word("--set=A=7"), "--set=A=7");
        assert_eq!(shell_word("a b"), "'a b'");
        assert_eq!(shell_word("it's"), r"'it'\''s'");
        assert_eq!(shell_word(""), "''");
    }

    #[test]
    fn the_script_runs_one_shard_per_task() {
        let job = JobArray {
            tasks: 3,
            cpus: 2,
            time: Some("01:00:00".into()),
            options: vec!["--partition=short".into()],
        };
        let words = ["/bin/swirl".to_string(), "sweep".into(), "--set=A=7".into()];
        let s = job_array_script(Path::new("/bin/swirl"), Path::new("/out"), &words, &job);
        assert!(s.starts_with("#!/bin/bash\n"));
        for line in [
            "#SBATCH --array=1-3",
            "#SBATCH --cpus-per-task=2",
            "#SBATCH --time=01:00:00",
            "#SBATCH --partition=short",
            "#SBATCH --output=/out/slurm/task-%a.log",
        ] {
            assert!(s.lines().any(|l| l == line), "{line} in\n{s}");
        }
        assert!(s.contains(
            "exec /bin/swirl sweep --set=A=7 --shard \"${SLURM_ARRAY_TASK_ID}/3\" --jobs"
        ));
    }
}
