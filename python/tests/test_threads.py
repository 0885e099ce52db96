"""Detections from four Python threads at once equal the serial ones: the GIL is released while
the library computes, and one model serves every thread."""

import threading

import vqgrasp


def test_four_threads_detect_what_one_does(released, cornell):
    model = vqgrasp.load(released)
    names = ["pcd0140", "pcd0150", "pcd0165", "pcd0100", "pcd0103", "pcd0160", "pcd0199", "pcd0105"]
    images = [(vqgrasp.read_image(cornell / f"{n}r.png"), vqgrasp.read_depth(cornell / f"{n}d.tiff"))
              for n in names]
    serial = [model.detect(rgb, depth, top_k=3).as_dicts() for rgb, depth in images]
    assert sum(map(len, serial)) >= len(names), "the images have grasps to compare"
    results = {}
    errors = []
    start = threading.Barrier(4)

    def work(thread):
        try:
            start.wait()
            for i in range(thread, len(images), 4):
                for _ in range(2):
                    results.setdefault(i, []).append(model.detect(*images[i], top_k=3).as_dicts())
        except Exception as e:  # reported below, not lost in the thread
            errors.append(e)

    threads = [threading.Thread(target=work, args=(t,)) for t in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert sorted(results) == list(range(len(images)))
    for i, found in results.items():
        assert found == [serial[i], serial[i]], names[i]
