//! Reading the engine's lines under limits: a line longer than [`Limits::max_line`] or one
//! that takes longer than [`Limits::line_deadline`] from its first byte to its newline ends
//! the connection (a hostile or broken peer), so neither a 1 GB line nor a client sending a
//! byte a second can exhaust memory or hold the server. Waiting between lines is not limited:
//! the engine may think as long as it likes between messages.

use std::io::{BufRead, ErrorKind};
use std::time::{Duration, Instant};

/// The bounds every line read from the engine must keep.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    /// Bytes in one line, newline included. The largest state of a 128x128 map with a few
    /// thousand units is a few MB in either language.
    pub max_line: usize,
    /// From a line's first byte to its newline.
    pub line_deadline: Duration,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            max_line: 16 << 20,
            line_deadline: Duration::from_secs(10),
        }
    }
}

/// Why no line came.
#[derive(Debug)]
pub enum LineError {
    /// The peer closed the connection (`partial` bytes of an unfinished line were dropped).
    Closed {
        partial: usize,
    },
    /// Over [`Limits::max_line`] bytes without a newline.
    TooLong {
        limit: usize,
    },
    /// The line was still unfinished [`Limits::line_deadline`] after its first byte.
    TooSlow {
        bytes: usize,
        after: Duration,
    },
    /// Not UTF-8 (the line was read whole and is skipped; the connection goes on).
    NotText {
        bytes: usize,
    },
    Io(std::io::Error),
}

impl std::fmt::Display for LineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LineError::Closed { partial: 0 } => write!(f, "the engine closed the connection"),
            LineError::Closed { partial } => write!(
                f,
                "the engine closed the connection in the middle of a line ({partial} bytes \
                 dropped)"
            ),
            LineError::TooLong { limit } => {
                write!(
                    f,
                    "a line longer than {limit} bytes; dropped the connection"
                )
            }
            LineError::TooSlow { bytes, after } => write!(
                f,
                "a line still unfinished {:.1} s after its first byte ({bytes} bytes so far); \
                 dropped the connection",
                after.as_secs_f64()
            ),
            LineError::NotText { bytes } => {
                write!(f, "a line of {bytes} bytes that is not UTF-8 text")
            }
            LineError::Io(e) => write!(f, "read failed: {e}"),
        }
    }
}

/// Read one line into `line` (without its `\n` or `\r\n`). The reader's stream must have a
/// read timeout (the deadline is checked whenever a read times out or returns); with none, a
/// silent peer blocks the read and only the size limit holds.
pub fn read_line(
    input: &mut impl BufRead,
    line: &mut String,
    bytes: &mut Vec<u8>,
    limits: Limits,
) -> Result<(), LineError> {
    line.clear();
    bytes.clear();
    let mut first_byte: Option<Instant> = None;
    loop {
        if let Some(t) = first_byte
            && t.elapsed() > limits.line_deadline
        {
            return Err(LineError::TooSlow {
                bytes: bytes.len(),
                after: t.elapsed(),
            });
        }
        let buf = match input.fill_buf() {
            Ok(b) => b,
            Err(e)
                if matches!(
                    e.kind(),
                    ErrorKind::WouldBlock | ErrorKind::TimedOut | ErrorKind::Interrupted
                ) =>
            {
                continue;
            }
            Err(e) => return Err(LineError::Io(e)),
        };
        if buf.is_empty() {
            return Err(LineError::Closed {
                partial: bytes.len(),
            });
        }
        first_byte.get_or_insert_with(Instant::now);
        let (take, done) = match buf.iter().position(|&b| b == b'\n') {
            Some(i) => (i + 1, true),
            None => (buf.len(), false),
        };
        if bytes.len() + take > limits.max_line {
            return Err(LineError::TooLong {
                limit: limits.max_line,
            });
        }
        bytes.extend_from_slice(&buf[..take]);
        input.consume(take);
        if done {
            bytes.pop();
            if bytes.last() == Some(&b'\r') {
                bytes.pop();
            }
            return match std::str::from_utf8(bytes) {
                Ok(s) => {
                    line.push_str(s);
                    Ok(())
                }
                Err(_) => Err(LineError::NotText { bytes: bytes.len() }),
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::{BufReader, Read};

    fn limits(max_line: usize) -> Limits {
        Limits {
            max_line,
            line_deadline: Duration::from_secs(5),
        }
    }

    fn read(input: &[u8], max: usize) -> Vec<Result<String, String>> {
        let mut r = BufReader::with_capacity(4, input);
        let (mut line, mut bytes) = (String::new(), Vec::new());
        let mut out = Vec::new();
        loop {
            match read_line(&mut r, &mut line, &mut bytes, limits(max)) {
                Ok(()) => out.push(Ok(line.clone())),
                Err(LineError::Closed { .. }) => return out,
                Err(e @ LineError::NotText { .. }) => out.push(Err(e.to_string())),
                Err(e) => {
                    out.push(Err(e.to_string()));
                    return out;
                }
            }
        }
    }

    #[test]
    fn lines_come_without_their_newline() {
        assert_eq!(
            read(b"welcome\r\nbudget 100 0\n\n", 64),
            vec![
                Ok("welcome".into()),
                Ok("budget 100 0".into()),
                Ok("".into())
            ]
        );
    }

    #[test]
    fn a_line_over_the_limit_ends_the_reading_without_buffering_it() {
        let long = [b'x'; 100];
        let got = read(&[&b"ack\n"[..], &long[..], b"\n"].concat(), 64);
        assert_eq!(got[0], Ok("ack".into()));
        assert!(
            got[1]
                .as_ref()
                .unwrap_err()
                .contains("longer than 64 bytes")
        );
    }

    #[test]
    fn a_line_that_is_not_text_is_skipped_and_reading_goes_on() {
        let got = read(b"\xff\xfe garbage\nack\n", 64);
        assert!(got[0].as_ref().unwrap_err().contains("not UTF-8"));
        assert_eq!(got[1], Ok("ack".into()));
    }

    /// A reader that hands out one byte per read, each after `delay`.
    struct Trickle<'a>(&'a [u8], Duration);

    impl Read for Trickle<'_> {
        fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
            std::thread::sleep(self.1);
            let Some((&b, rest)) = self.0.split_first() else {
                return Ok(0);
            };
            buf[0] = b;
            self.0 = rest;
            Ok(1)
        }
    }

    #[test]
    fn a_line_that_trickles_in_past_the_deadline_is_refused() {
        let mut r = BufReader::new(Trickle(
            b"getAction 0 and much more\n",
            Duration::from_millis(20),
        ));
        let (mut line, mut bytes) = (String::new(), Vec::new());
        let l = Limits {
            max_line: 1 << 10,
            line_deadline: Duration::from_millis(100),
        };
        let e = read_line(&mut r, &mut line, &mut bytes, l).unwrap_err();
        assert!(matches!(e, LineError::TooSlow { .. }), "{e}");
    }
}
