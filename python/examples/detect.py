#!/usr/bin/env python3
"""Detects the best grasp in one image with a trained vqgrasp checkpoint, prints it, and writes
the image with the grasps and the Q, angle and width maps beside it as a PNG.

    python3 detect.py IMAGE --checkpoint runs/rggcnn2/best.safetensors [--depth D.tiff]
                      [--grasps N] [--overlay grasps.png]
"""

import argparse
import json

import vqgrasp


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("image", help="a colour image (pcdNNNNr.png or any)")
    parser.add_argument("--checkpoint", required=True, help="a grasp model checkpoint")
    parser.add_argument("--depth", help="a float32 depth TIFF (metres), for depth models")
    parser.add_argument("--grasps", type=int, default=1, help="how many grasps, best first")
    parser.add_argument("--overlay", default="grasps.png", help="the picture to write")
    args = parser.parse_args()

    model = vqgrasp.load(args.checkpoint)
    rgb = vqgrasp.read_image(args.image)
    depth = vqgrasp.read_depth(args.depth) if args.depth else None
    found = model.detect(rgb, depth, top_k=args.grasps)
    if found.best is None:
        print("no grasp above the quality threshold")
    for rank, grasp in enumerate(found, 1):
        print(f"{rank}: {json.dumps(grasp.as_dict())}")
    vqgrasp.write_png(args.overlay, found.overlay(rgb))
    print(f"overlay: {args.overlay}")


if __name__ == "__main__":
    main()
