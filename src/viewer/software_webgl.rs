//! Whether the page's WebGL is a software rasterizer, from the renderer's name as the
//! browser gives it (`WEBGL_debug_renderer_info`). On one, the page draws its window
//! with WebGL and its panels with the CPU rasterizer: in headless Chromium on
//! SwiftShader, wgpu's window takes twice the frame that WebGL's does, with the panels
//! on either (docs/performance.md, "In the browser"), as lavapipe's does natively.

/// Words in a renderer's name that mark a software rasterizer (lower case), and the name
/// the status line gives it: the ones wgpu's WebGL backend takes for a CPU, and WARP.
const SOFTWARE_RENDERERS: [(&str, &str); 4] = [
    ("swiftshader", "SwiftShader"),
    ("llvmpipe", "llvmpipe"),
    ("mesa offscreen", "Mesa offscreen"),
    ("basic render driver", "WARP"),
];

/// The software rasterizer that `renderer` (a WebGL renderer's name) is, if it is one.
#[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
#[must_use]
pub fn software_renderer(renderer: &str) -> Option<&'static str> {
    let renderer = renderer.to_lowercase();
    SOFTWARE_RENDERERS
        .iter()
        .find(|(words, _)| renderer.contains(words))
        .map(|(_, name)| *name)
}

#[cfg(test)]
mod tests {
    use super::software_renderer;

    /// The names browsers give: Chromium's SwiftShader and Edge's WARP through ANGLE, and
    /// Firefox's llvmpipe are software; hardware GPUs through ANGLE, and names the
    /// browser hides, are not.
    #[test]
    fn software_renderers_are_told_from_gpus_by_name() {
        let chromium = "ANGLE (Google, Vulkan 1.3.0 (SwiftShader Device (Subzero) (0x0000C0DE)), SwiftShader driver)";
        assert_eq!(software_renderer(chromium), Some("SwiftShader"));
        let edge = "ANGLE (Microsoft, Microsoft Basic Render Driver (0x0000008C) Direct3D11 vs_5_0 ps_5_0, D3D11)";
        assert_eq!(software_renderer(edge), Some("WARP"));
        assert_eq!(
            software_renderer("llvmpipe (LLVM 15.0.6, 256 bits)"),
            Some("llvmpipe")
        );
        for gpu in [
            "ANGLE (NVIDIA, NVIDIA GeForce RTX 3060 (0x00002503) Direct3D11 vs_5_0 ps_5_0, D3D11)",
            "ANGLE (Intel, Mesa Intel(R) UHD Graphics 620 (KBL GT2), OpenGL 4.6)",
            "Apple GPU",
            "WebKit WebGL",
            "",
        ] {
            assert_eq!(software_renderer(gpu), None, "{gpu}");
        }
    }
}
