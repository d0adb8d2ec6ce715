//! Run a command as a child process with a wall-clock cap: the solvers have no
//! cancellation hook, so a case that must be stoppable runs in its own process, which is
//! killed (by its process id, through [`std::process::Child::kill`]) when the cap passes.
//!
//! The child's standard input is a pipe that this process holds open and never writes:
//! it reaches end-of-file exactly when this process is gone, however it ended (SIGTERM,
//! SIGKILL, a panic), and the child watches it ([`exit_when_parent_dies`]), so no worker
//! outlives its parent.

use std::io::Read;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How a capped child ended.
#[derive(Debug)]
pub enum ChildOutcome {
    /// It exited (successfully or not) within the cap.
    Exited {
        status: ExitStatus,
        stdout: Vec<u8>,
        stderr: Vec<u8>,
        wall: Duration,
    },
    /// It was still running at the cap and was killed.
    TimedOut { wall: Duration },
}

/// Longest sleep between two polls of the child (s): a finished child is noticed within it.
const MAX_POLL: Duration = Duration::from_millis(20);

fn drain<R: Read + Send + 'static>(pipe: Option<R>) -> JoinHandle<Vec<u8>> {
    std::thread::spawn(move || {
        let mut buf = Vec::new();
        if let Some(mut p) = pipe {
            // A read error leaves what was read; the exit status tells the rest.
            let _ = p.read_to_end(&mut buf);
        }
        buf
    })
}

fn kill_and_reap(child: &mut Child) {
    // Errors mean the child has already exited; either way it is reaped below.
    let _ = child.kill();
    let _ = child.wait();
}

/// In a worker: end this process (status 1) as soon as standard input reaches
/// end-of-file, i.e. when the parent that holds its write end has gone.
pub fn exit_when_parent_dies() {
    std::thread::spawn(|| {
        let mut buf = [0u8; 64];
        let mut stdin = std::io::stdin();
        // Reads only return at end-of-file or an error: the parent never writes.
        while let Ok(n) = stdin.read(&mut buf) {
            if n == 0 {
                break;
            }
        }
        std::process::exit(1);
    });
}

/// Run `cmd` (standard input a pipe held open until it ends, standard output and error
/// captured) for at most `cap`; `None` is no cap.
pub fn run_capped(mut cmd: Command, cap: Option<Duration>) -> std::io::Result<ChildOutcome> {
    let start = Instant::now();
    let mut child = cmd
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()?;
    let out = drain(child.stdout.take());
    let err = drain(child.stderr.take());
    let mut pause = Duration::from_millis(1);
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) => {}
            Err(e) => {
                kill_and_reap(&mut child);
                return Err(e);
            }
        }
        let wall = start.elapsed();
        if cap.is_some_and(|c| wall >= c) {
            kill_and_reap(&mut child);
            // The pipes close with the child; the readers finish.
            let _ = out.join();
            let _ = err.join();
            return Ok(ChildOutcome::TimedOut { wall });
        }
        let left = cap.map_or(MAX_POLL, |c| c.saturating_sub(wall));
        std::thread::sleep(pause.min(left).max(Duration::from_micros(100)));
        pause = (pause * 2).min(MAX_POLL);
    };
    let stdout = out.join().unwrap_or_default();
    let stderr = err.join().unwrap_or_default();
    Ok(ChildOutcome::Exited {
        status,
        stdout,
        stderr,
        wall: start.elapsed(),
    })
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    #[test]
    fn a_quick_child_exits_with_its_output() {
        let mut cmd = Command::new("sh");
        cmd.args(["-c", "echo out; echo err >&2; exit 3"]);
        match run_capped(cmd, Some(Duration::from_secs(20))).unwrap() {
            ChildOutcome::Exited {
                status,
                stdout,
                stderr,
                ..
            } => {
                assert_eq!(status.code(), Some(3));
                assert_eq!(stdout, b"out\n");
                assert_eq!(stderr, b"err\n");
            }
            other => panic!("expected an exit, got {other:?}"),
        }
    }

    #[test]
    fn a_slow_child_is_killed_at_the_cap() {
        let mut cmd = Command::new("sleep");
        cmd.arg("30");
        let t = Instant::now();
        match run_capped(cmd, Some(Duration::from_millis(200))).unwrap() {
            ChildOutcome::TimedOut { wall } => {
                assert!(wall >= Duration::from_millis(200), "{wall:?}");
            }
            other => panic!("expected a timeout, got {other:?}"),
        }
        // Killed, not waited for: well under the child's 30 s.
        assert!(t.elapsed() < Duration::from_secs(10), "{:?}", t.elapsed());
    }
}
