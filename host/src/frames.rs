//! Frames to files, for `bot-host render`: an animated GIF, or PNGs, with integer upscaling.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use bot_host_sdk::Frame;

/// `frame` with every pixel drawn as a `k`×`k` square.
pub fn upscale(frame: &Frame, k: usize) -> Frame {
    if k <= 1 {
        return frame.clone();
    }
    let (w, h) = (frame.width * k, frame.height * k);
    let mut rgb = vec![0u8; w * h * 3];
    for y in 0..h {
        for x in 0..w {
            let src = ((y / k) * frame.width + x / k) * 3;
            let dst = (y * w + x) * 3;
            rgb[dst..dst + 3].copy_from_slice(&frame.rgb[src..src + 3]);
        }
    }
    Frame {
        width: w,
        height: h,
        rgb,
    }
}

/// Where frames go.
pub enum FrameSink {
    /// One animated GIF (looping), `delay` hundredths of a second a frame.
    Gif {
        path: PathBuf,
        delay: u16,
        encoder: Option<gif::Encoder<BufWriter<File>>>,
    },
    /// One PNG a frame: `path` itself when one frame is drawn, else `STEM-TTTTTT.png` beside
    /// it, `T` the frame's step.
    Png { path: PathBuf, single: bool },
}

impl std::fmt::Debug for FrameSink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FrameSink::Gif { path, delay, .. } => {
                write!(f, "Gif({}, {delay} cs a frame)", path.display())
            }
            FrameSink::Png { path, single } => {
                write!(f, "Png({}, single {single})", path.display())
            }
        }
    }
}

impl FrameSink {
    /// The sink for `--out path` (`.gif` or `.png`), drawing `frames` frames at `fps`.
    pub fn for_path(path: &Path, frames: usize, fps: u32) -> anyhow::Result<FrameSink> {
        match path.extension().and_then(|e| e.to_str()) {
            Some("gif") => Ok(FrameSink::Gif {
                path: path.to_owned(),
                delay: (100 / fps.clamp(1, 100)) as u16,
                encoder: None,
            }),
            Some("png") => Ok(FrameSink::Png {
                path: path.to_owned(),
                single: frames == 1,
            }),
            _ => bail!(
                "--out {}: name a .gif (an animation) or a .png (one file per frame)",
                path.display()
            ),
        }
    }

    /// Add the frame of step `t`.
    pub fn push(&mut self, t: usize, frame: &Frame) -> anyhow::Result<()> {
        match self {
            FrameSink::Gif {
                path,
                delay,
                encoder,
            } => {
                let (w, h) = (dim(frame.width)?, dim(frame.height)?);
                if encoder.is_none() {
                    let file = File::create(&*path)
                        .with_context(|| format!("--out {}: cannot create", path.display()))?;
                    let mut e = gif::Encoder::new(BufWriter::new(file), w, h, &[])?;
                    e.set_repeat(gif::Repeat::Infinite)?;
                    *encoder = Some(e);
                }
                let mut f = gif::Frame::from_rgb_speed(w, h, &frame.rgb, 10);
                f.delay = *delay;
                let e = encoder.as_mut().expect("created above");
                e.write_frame(&f)
                    .with_context(|| format!("--out {}: writing frame {t}", path.display()))?;
                Ok(())
            }
            FrameSink::Png { path, single } => {
                let file = if *single {
                    path.clone()
                } else {
                    let stem = path
                        .file_stem()
                        .map_or_else(|| "frame".to_owned(), |s| s.to_string_lossy().into_owned());
                    path.with_file_name(format!("{stem}-{t:06}.png"))
                };
                write_png(&file, frame)
                    .with_context(|| format!("--out {}: writing frame {t}", file.display()))
            }
        }
    }

    /// Flush what is buffered.
    pub fn finish(self) -> anyhow::Result<()> {
        if let FrameSink::Gif {
            encoder: Some(e), ..
        } = self
        {
            let mut w = e.into_inner()?;
            std::io::Write::flush(&mut w)?;
        }
        Ok(())
    }
}

fn dim(n: usize) -> anyhow::Result<u16> {
    u16::try_from(n).map_err(|_| anyhow::anyhow!("a frame of {n} pixels is too big for a GIF"))
}

fn write_png(path: &Path, frame: &Frame) -> anyhow::Result<()> {
    encode_png(BufWriter::new(File::create(path)?), frame)
}

/// `frame` as the bytes of a PNG file.
pub fn png_bytes(frame: &Frame) -> Vec<u8> {
    let mut out = Vec::new();
    encode_png(&mut out, frame).expect("encoding into memory does not fail");
    out
}

fn encode_png<W: std::io::Write>(out: W, frame: &Frame) -> anyhow::Result<()> {
    let mut enc = png::Encoder::new(out, frame.width as u32, frame.height as u32);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut w = enc.write_header()?;
    w.write_image_data(&frame.rgb)?;
    w.finish()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn upscaling_repeats_each_pixel_in_a_square() {
        let f = Frame {
            width: 2,
            height: 1,
            rgb: vec![1, 2, 3, 4, 5, 6],
        };
        let g = upscale(&f, 2);
        assert_eq!((g.width, g.height), (4, 2));
        assert_eq!(&g.rgb[..12], &[1, 2, 3, 1, 2, 3, 4, 5, 6, 4, 5, 6]);
        assert_eq!(&g.rgb[12..], &g.rgb[..12]);
    }

    #[test]
    fn an_output_that_is_neither_gif_nor_png_is_refused_by_name() {
        let e = FrameSink::for_path(Path::new("game.mp4"), 3, 10).unwrap_err();
        assert_eq!(
            e.to_string(),
            "--out game.mp4: name a .gif (an animation) or a .png (one file per frame)"
        );
    }
}
