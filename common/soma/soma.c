#include "soma/soma.h"

#include <stddef.h>

const soma_piece_t SOMA_PIECES[SOMA_NUM_PIECES] = {
    {'V', 3, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
    {'L', 4, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}}},
    {'T', 4, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}}},
    {'Z', 4, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, -1, 0}}},
    {'A', 4, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 1}}},
    {'B', 4, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, -1}}},
    {'P', 4, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
};

const soma_piece_t *soma_piece(char name)
{
    for (size_t i = 0; i < SOMA_NUM_PIECES; i++)
        if (SOMA_PIECES[i].name == name) return &SOMA_PIECES[i];
    return NULL;
}

void soma_com_cells(const soma_piece_t *p, double com[3]) { part_com_cells(p, com); }

double soma_piece_mass_kg(const soma_piece_t *p, double cube_m, double density_kg_m3)
{
    return (double)p->num_cells * cube_m * cube_m * cube_m * density_kg_m3;
}
