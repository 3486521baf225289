"""Boolean Map Saliency without ROS: no saliency in a uniform image, the salient object wins, and the
one-pass border reconstruction equals the reference's per-threshold flood fill."""
import cv2
import numpy as np
import pytest
from skimage import data

from overt_attention.bms import _border_levels, _channels, depth_weights, find_peaks, saliency_map


def reference_surrounded(mask: np.ndarray) -> np.ndarray:
    """The reference algorithm: flood-fill from every border pixel (8-connected); unreached = surrounded."""
    filled = mask.copy()
    h, w = mask.shape
    flood = np.zeros((h + 2, w + 2), np.uint8)
    for y in range(h):
        for x in range(w):
            if (y in (0, h - 1) or x in (0, w - 1)) and filled[y, x] == 1:
                cv2.floodFill(filled, flood, (x, y), 2, flags=8)
    return filled == 1


def test_uniform_image_has_no_saliency_and_no_peaks():
    flat = np.full((120, 160, 3), 128, np.uint8)
    sal = saliency_map(flat)
    assert sal.max() == 0.0 and find_peaks(sal, 5, 0.5, 50, 4.0) == []


def test_a_coloured_square_on_grey_is_the_most_salient_place():
    img = np.full((120, 160, 3), 120, np.uint8)
    cv2.rectangle(img, (100, 30), (125, 55), (220, 40, 40), -1)
    sal = saliency_map(img)
    (x, y, score), *_ = find_peaks(sal, 5, 0.5, 50, 1.0)
    assert 95 <= x <= 130 and 25 <= y <= 60 and score == pytest.approx(1.0)
    inside = sal[30:56, 100:126].mean()
    assert inside > 4 * sal[:, :60].mean()


@pytest.mark.parametrize("photo", ["coffee", "chelsea", "astronaut"])
def test_saliency_concentrates_on_the_object_of_real_photos(photo):
    img = cv2.resize(getattr(data, photo)(), (160, 120), interpolation=cv2.INTER_AREA)
    sal = saliency_map(img)
    border = np.concatenate([sal[:8].ravel(), sal[-8:].ravel(), sal[:, :8].ravel(), sal[:, -8:].ravel()])
    centre = sal[30:90, 40:120]
    assert centre.mean() > 1.5 * border.mean(), (centre.mean(), border.mean())


def test_one_pass_reconstruction_matches_the_reference_flood_fill():
    rng = np.random.default_rng(0)
    img = cv2.GaussianBlur(rng.integers(0, 255, (40, 50, 3), dtype=np.uint8), (0, 0), 2)
    ch = _channels(img, "lab")[0]
    above, below = _border_levels(ch)
    f = ch.astype(np.float32)
    for t in range(int(ch.min()), int(ch.max()), 8):
        boolean = (ch > t).astype(np.uint8)
        assert np.array_equal(reference_surrounded(boolean), (f > t) & (above <= t)), t
        assert np.array_equal(reference_surrounded(1 - boolean), (f <= t) & (below > t)), t


def test_peaks_keep_their_distance_and_depth_weights():
    sal = np.zeros((120, 160), np.float32)
    sal[60, 80], sal[62, 85], sal[20, 20] = 1.0, 0.9, 0.7
    peaks = find_peaks(sal, 5, 0.5, 50, 4.0)
    assert [round(p[2], 1) for p in peaks] == [1.0, 0.7]       # the 0.9 one is within 50 px of the first
    depth = np.array([[0.1, 1.0, 20.0, np.nan]], np.float32)
    assert depth_weights(depth, 0.3, 10.0, 0.2).tolist() == [[pytest.approx(0.2), 1.0, pytest.approx(0.2),
                                                              pytest.approx(0.2)]]


def test_compiled_paths_equal_the_numpy_ones():
    """The numba reconstruction (Vincent's hybrid algorithm) and map sum give exactly what the iterative
    numpy reconstruction and the BLAS sum give, on photos and on noise."""
    import cv2
    from skimage import data

    from overt_attention import bms
    assert bms.HAVE_COMPILED
    rng = np.random.default_rng(1)
    for img in (data.coffee(), data.astronaut(), rng.integers(0, 255, (120, 160, 3), dtype=np.uint8)):
        for ch in bms._channels(cv2.resize(img, (160, 120)), "lab"):
            seed = np.zeros_like(ch)
            seed[0], seed[-1], seed[:, 0], seed[:, -1] = ch[0], ch[-1], ch[:, 0], ch[:, -1]
            assert np.array_equal(bms._reconstruct_hybrid(seed, ch), bms._reconstruct(seed, ch, True))
        above, below = bms._border_levels(ch)
        t0, n = int(ch.min()), len(range(int(ch.min()), int(ch.max()), 8))
        compiled = bms._boolean_maps(ch, above, below, t0, 8, n)
        bms.HAVE_COMPILED = False
        try:
            assert np.array_equal(compiled, bms._boolean_maps(ch, above, below, t0, 8, n))   # the table gather
        finally:
            bms.HAVE_COMPILED = True
    flat = (rng.random((500, 40)) > 0.6).astype(np.uint8)
    flat[:, 3] = 0                                          # an empty map adds nothing
    assert np.allclose(bms._normalised_sum(flat), bms._normalised_sum_numpy(flat), atol=1e-5)


def test_saliency_reads_raw_and_compressed_colour_and_depth():
    from sensor_msgs.msg import CompressedImage, Image

    from dec_common.images import encode_compressed_depth
    from overt_attention.saliency_node import depth_msg_to_m, image_msg_to_rgb
    mm = np.full((24, 32), 1500, np.uint16)
    mm[0, 0] = 0                                             # invalid pixel
    raw = Image(height=24, width=32, encoding="16UC1", step=64, data=mm.tobytes())
    packed = CompressedImage(format="16UC1; compressedDepth png", data=encode_compressed_depth(mm))
    for msg in (raw, packed):
        depth = depth_msg_to_m(msg)
        assert depth.shape == (24, 32) and depth[0, 0] == 0.0 and np.allclose(depth[1:, 1:], 1.5)
    rgb = np.zeros((24, 32, 3), np.uint8)
    rgb[..., 0] = 200
    ok, jpeg = cv2.imencode(".png", rgb[..., ::-1])
    for msg in (Image(height=24, width=32, encoding="rgb8", step=96, data=rgb.tobytes()),
                CompressedImage(format="png", data=jpeg.tobytes())):
        assert image_msg_to_rgb(msg)[5, 5, 0] == 200


def test_ahead_of_time_kernels_equal_the_jit_ones(tmp_path):
    """The kernels as the set-up compiles them (dec_common.aot, no numba in the node) give what numba's JIT
    gives: the reconstruction and the maps exactly, the sum within float rounding."""
    import cv2
    from numba import njit
    from skimage import data

    from dec_common import aot
    from overt_attention import bms, bms_kernels
    aot.build(bms_kernels.KERNELS, tmp_path)
    compiled = aot.load(bms_kernels.KERNELS, tmp_path)
    assert compiled is not None
    jit_hybrid, jit_maps = njit(bms_kernels.hybrid), njit(bms_kernels.range_maps)
    rng = np.random.default_rng(2)
    for img in (data.coffee(), rng.integers(0, 255, (120, 160, 3), dtype=np.uint8)):
        for ch in bms._channels(cv2.resize(img, (160, 120)), "lab"):
            seed = np.zeros_like(ch)
            seed[0], seed[-1], seed[:, 0], seed[:, -1] = ch[0], ch[-1], ch[:, 0], ch[:, -1]
            a, a_done = compiled.hybrid(seed.copy(), ch)
            b, b_done = jit_hybrid(seed.copy(), ch)
            assert a_done and b_done and np.array_equal(a, b)
            k = [np.clip(x.astype(np.intp).ravel() // 8, 0, 32) for x in (a, ch, np.full_like(ch, 255))]
            assert np.array_equal(compiled.range_maps(*k, 32), jit_maps(*k, 32))
    flat = (rng.random((500, 40)) > 0.6).astype(np.uint8)
    assert np.allclose(compiled.normalised_sum(flat), bms._normalised_sum_numpy(flat), atol=1e-5)
