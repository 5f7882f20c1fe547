"""The issue's reference loop: cv2.imread(..., IMREAD_GRAYSCALE) + cv2.aruco.detectMarkers on two
threads, over the files listed (one per line) in argv[1]. Prints the best round's seconds of
1 + argv[2] rounds (default 4 after the first, which warms the page cache and the pool), the
markers found, and the CPU seconds (all threads) of the round with the least.
Run by bench_annotate with Debian's /usr/bin/python3 (python3-opencv); not part of the product."""
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import cv2

files = [line.strip() for line in open(sys.argv[1], encoding="utf-8") if line.strip()]
dictionary = cv2.aruco.Dictionary_get(cv2.aruco.DICT_ARUCO_ORIGINAL)
parameters = cv2.aruco.DetectorParameters_create()


def detect(path):
    gray = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    _, ids, _ = cv2.aruco.detectMarkers(gray, dictionary, parameters=parameters)
    return 0 if ids is None else len(ids)


rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 4
best = best_cpu = float("inf")
for _ in range(1 + rounds):
    start, start_cpu = time.perf_counter(), time.process_time()
    with ThreadPoolExecutor(2) as pool:
        found = sum(pool.map(detect, files))
    best = min(best, time.perf_counter() - start)
    best_cpu = min(best_cpu, time.process_time() - start_cpu)
print(f"{best:.4f} {found} {best_cpu:.4f}")
