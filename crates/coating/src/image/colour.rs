//! The study's colour code of triangle IDs (Eqs. 14-17), used to export ID
//! images like Fig. 3. Inside pancoat the ID buffer holds the integer ID
//! itself, which is exactly equivalent.

/// The largest ID the colour code can hold: 255^3 - 1.
pub const MAX_COLOUR_ID: u32 = 255 * 255 * 255 - 1;

/// The reserved background colour, white (Section 3.2).
pub const BACKGROUND: [u8; 3] = [255, 255, 255];

/// The colour of triangle ID `p` (Eqs. 14-16): R = p % 255, G = [p / 255]
/// (then % 255 once p >= 65025), B = [p / 65025]. Every component lies in
/// 0..=254, so white stays free for the background. `None` above
/// [`MAX_COLOUR_ID`].
pub fn id_to_colour(p: u32) -> Option<[u8; 3]> {
    if p > MAX_COLOUR_ID {
        return None;
    }
    let red = p % 255;
    let green = if p < 65025 { p / 255 } else { (p / 255) % 255 };
    let blue = p / 65025;
    Some([red as u8, green as u8, blue as u8])
}

/// The triangle ID of a colour (Eq. 17): p = 65025 B + 255 G + R; `None`
/// for the background or a component of 255.
pub fn colour_to_id([red, green, blue]: [u8; 3]) -> Option<u32> {
    if red == 255 || green == 255 || blue == 255 {
        return None;
    }
    Some(65025 * blue as u32 + 255 * green as u32 + red as u32)
}
