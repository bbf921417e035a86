#pragma once

int clamp_low(int v, int lo);
int twice(int v);
int lookup(const int* table, int i);
int third(const int* table);
void drain(int& n);
