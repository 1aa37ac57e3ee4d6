//! The masks of a frame as one RGB image, PNG encoded, the way LeRobot stores an `image`
//! feature: the tape mask in the red channel, the fingertip mask in the green, 255 where
//! set; blue is 0. Three channels, not one or two: LeRobot takes a one-channel camera for
//! a depth map, and its ACT's ResNet backbone reads RGB.

use hal::Mask;

/// Encode a frame's tape and fingertip masks (of equal size) as an RGB PNG.
pub fn encode(tape: &Mask, fingertip: &Mask) -> Result<Vec<u8>, String> {
    if (tape.width, tape.height) != (fingertip.width, fingertip.height) {
        return Err(format!(
            "the tape mask is {}×{} but the fingertip mask {}×{}",
            tape.width, tape.height, fingertip.width, fingertip.height
        ));
    }
    let mut rgb = Vec::with_capacity(tape.data.len() * 3);
    for (t, f) in tape.data.iter().zip(&fingertip.data) {
        rgb.extend([if *t { 255 } else { 0 }, if *f { 255 } else { 0 }, 0]);
    }
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, tape.width, tape.height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    // Masks are a few blobs: the fast deflate already makes them a few hundred bytes.
    encoder.set_compression(png::Compression::Fast);
    let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(&rgb).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(out)
}

/// Decode an image back into the tape and fingertip masks (a channel above half is set),
/// checking that it is `width`×`height` with at least three channels.
pub fn decode(png_bytes: &[u8], width: u32, height: u32) -> Result<(Mask, Mask), String> {
    let mut decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder
        .read_info()
        .map_err(|e| format!("not a PNG image: {e}"))?;
    let (color, _) = reader.output_color_type();
    let channels = match color {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        other => {
            return Err(format!(
                "a {other:?} image, expected RGB (tape in red, fingertip in green)"
            ));
        }
    };
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| "an image too large to decode".to_string())?;
    let mut buf = vec![0u8; size];
    let frame = reader
        .next_frame(&mut buf)
        .map_err(|e| format!("a broken PNG image: {e}"))?;
    if (frame.width, frame.height) != (width, height) {
        return Err(format!(
            "a {}×{} image, expected {width}×{height} (the feature's shape)",
            frame.width, frame.height
        ));
    }
    let stride = frame.line_size;
    let mut tape = Mask::new(width, height);
    let mut fingertip = Mask::new(width, height);
    for v in 0..height as usize {
        let row = &buf[v * stride..v * stride + width as usize * channels];
        for (u, px) in row.chunks_exact(channels).enumerate() {
            let i = v * width as usize + u;
            tape.data[i] = px[0] >= 128;
            fingertip.data[i] = px[1] >= 128;
        }
    }
    Ok((tape, fingertip))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks_come_back_from_their_png_and_other_images_are_refused() {
        let mut tape = Mask::new(8, 5);
        let mut tip = Mask::new(8, 5);
        for (u, v) in [(0, 0), (7, 4), (3, 2)] {
            tape.set(u, v, true);
        }
        tip.set(3, 2, true);
        tip.set(5, 1, true);
        let png = encode(&tape, &tip).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        assert_eq!(decode(&png, 8, 5).unwrap(), (tape.clone(), tip));
        let e = decode(&png, 8, 6).unwrap_err();
        assert!(e.contains("8×5 image, expected 8×6"), "{e}");
        assert!(decode(&png[..png.len() / 2], 8, 5).is_err());
        assert!(
            decode(b"not an image", 8, 5)
                .unwrap_err()
                .contains("not a PNG")
        );
        assert!(encode(&tape, &Mask::new(4, 4)).is_err());
    }
}
